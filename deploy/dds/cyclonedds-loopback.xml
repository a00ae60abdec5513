<?xml version="1.0" encoding="UTF-8" ?>
<!-- Single host: loopback only, no multicast, unicast discovery to 127.0.0.1.
     Every test, the demo and the README's commands run with
     CYCLONEDDS_URI=file://<this file>, so nothing leaves the machine. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Room for the tracker, a standby, the sim and test tools at once. -->
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
