<?xml version="1.0" encoding="UTF-8" ?>
<!-- Two hosts (the tracker beside the radar, the sim or the aircraft link on
     another): the interface is chosen explicitly, never guessed, and the
     other host is a unicast peer, which is all discovery needs where the
     network has no multicast. Cyclone expands the variables when it loads:
       ALS_DDS_INTERFACE  the interface to use (e.g. eth1, veth-a)     required
       ALS_DDS_PEER       the other host's address                      required
       ALS_DDS_MULTICAST  true (default) or false (unicast only)
     e.g. CYCLONEDDS_URI=file:///etc/als/cyclonedds-two-hosts.xml
          ALS_DDS_INTERFACE=eth1 ALS_DDS_PEER=192.0.2.10 als-tracker -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${ALS_DDS_INTERFACE}"/>
      </Interfaces>
      <AllowMulticast>${ALS_DDS_MULTICAST:-true}</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="${ALS_DDS_PEER}"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
