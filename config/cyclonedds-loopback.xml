<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback-only Cyclone DDS: every participant this project starts uses this file through
     CYCLONEDDS_URI. No multicast, no external interface; discovery by unicast to 127.0.0.1. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" priority="default" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Sizing>
      <!-- Each receive thread fills one buffer, message after message, then takes a new one and
           frees the old. Its pages become resident as it fills, so the RSS of a quiet thread climbs
           until its buffer is replaced: Cyclone's 1 MiB took over an hour at the node and looked
           like a leak (docs/benchmarks.md, "Memory over hours"); 256 KiB bounds the climb. -->
      <ReceiveBufferSize>256KiB</ReceiveBufferSize>
    </Sizing>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
