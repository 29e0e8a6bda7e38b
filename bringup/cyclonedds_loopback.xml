<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration for one machine: loopback only, unicast discovery, settings for
     multi-MB samples (meshes). Select it with CYCLONEDDS_URI=file://$PWD/bringup/cyclonedds_loopback.xml
     (the bringup scripts do). NBV_DDS_TAG isolates parallel runs on the same domain. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Loopback MTU is 64 KiB: large messages and fragments cut the packet count. -->
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>16000B</FragmentSize>
    </General>
    <Discovery>
      <!-- Required with AllowMulticast=false; raised from 9 so that more processes fit. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers><Peer Address="127.0.0.1"/></Peers>
      <Tag>${NBV_DDS_TAG:-}</Tag>
    </Discovery>
    <Internal>
      <!-- The main lever for multi-MB reliable samples; min stays "default" so that participant
           creation never fails when net.core.rmem_max is lower. -->
      <SocketReceiveBufferSize min="default" max="64MiB"/>
      <Watermarks><WhcHigh>64MiB</WhcHigh></Watermarks>
    </Internal>
    <Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>
  </Domain>
</CycloneDDS>
