<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS profiles of hopnav's participants, loaded by the node, replay and
     echo (node.profiles_file + node.participant_profile in the config).
     Images are large: a 1280 x 960 rgb8 frame is 3.7 MB, more than Fast DDS's
     default 512 KiB shared-memory segment and its ~208 KB socket buffers, so
     both are raised (4 MB is this machine's net.core.rmem_max; the kernel
     caps a larger request there). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hopnav_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <maxMessageSize>16777216</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hopnav_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="hopnav_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>hopnav_shm</transport_id>
          <transport_id>hopnav_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- The same over UDP only (for the transport benchmark, or hosts without /dev/shm). -->
    <participant profile_name="hopnav_participant_udp">
      <rtps>
        <userTransports>
          <transport_id>hopnav_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
