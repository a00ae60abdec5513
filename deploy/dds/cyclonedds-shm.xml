<?xml version="1.0" encoding="UTF-8" ?>
<!-- Single host with Cyclone's shared-memory transport (iceoryx): loopback
     only, no multicast, as cyclonedds-loopback.xml, and SharedMemory on.
     It needs the iceoryx daemon running (Debian: iceoryx, `iox-roudi`) and
     the programs run with dds.shared_memory = true, which leaves the DDS
     deadline out of the radar and command endpoints: Cyclone 0.10 takes no
     endpoint with a finite deadline onto shared memory. Each program logs
     which endpoints got it. Discovery and every other topic stay on UDP. -->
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
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <SharedMemory>
      <Enable>true</Enable>
      <LogLevel>warn</LogLevel>
    </SharedMemory>
  </Domain>
</CycloneDDS>
