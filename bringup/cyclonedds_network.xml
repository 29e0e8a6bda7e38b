<?xml version="1.0" encoding="UTF-8"?>
<!-- Template for running components on several machines (e.g. mesh_oracle workers with
     shard=i/N on other hosts). Replace the interface name and list every host as a peer, or
     remove AllowMulticast / ParticipantIndex / Peers to use multicast discovery on a LAN.
     Keep FragmentSize at the default on real NICs (MTU-sized). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="eth0"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="HOST_A"/>
        <Peer Address="HOST_B"/>
      </Peers>
      <Tag>${NBV_DDS_TAG:-}</Tag>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="64MiB"/>
      <Watermarks><WhcHigh>64MiB</WhcHigh></Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
