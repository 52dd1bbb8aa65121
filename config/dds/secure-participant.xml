<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS (2.9) participant profiles for pdrnav's live mode with DDS Security.

  pdrnav_secure           normal use: UDPv4 on every interface, multicast discovery
                          (works across hosts and containers; shared memory is off on purpose,
                          see useBuiltinTransports below)
  pdrnav_secure_loopback  tests on one machine: UDPv4 bound to 127.0.0.1 only, discovery via
                          the unicast initial peer 127.0.0.1

  Both turn on the three builtin security plugins (authentication PKI-DH, access control
  Access-Permissions, cryptography AES-GCM-GMAC). The files of the identity are NOT here, the
  XML cannot know where the PKI directory is (see tools/make-test-pki.sh): the program adds,
  per role R (node, console, replay), these participant properties at run time, each value
  "file://" followed by the absolute path, e.g. file:///etc/pdrnav/pki/ca.pem (Fast DDS 2.9
  refuses "file:/etc/..." with "Unsupported URI format"; "file://rel/path" would be taken
  relative to the working directory, so the program makes the path absolute):
    dds.sec.auth.builtin.PKI-DH.identity_ca                  file://<pki>/ca.pem
    dds.sec.auth.builtin.PKI-DH.identity_certificate         file://<pki>/R.pem
    dds.sec.auth.builtin.PKI-DH.private_key                  file://<pki>/R.key
    dds.sec.access.builtin.Access-Permissions.permissions_ca file://<pki>/ca.pem
    dds.sec.access.builtin.Access-Permissions.governance     file://<pki>/governance.p7s
    dds.sec.access.builtin.Access-Permissions.permissions    file://<pki>/permissions-R.p7s
  Without them participant creation fails (the plugins are enabled but have no identity).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- All interfaces: what the live system uses between hosts/containers. -->
      <transport_descriptor>
        <transport_id>pdrnav_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <!-- Loopback only: tests cannot leak to, or be disturbed by, the network. Unicast
           discovery to participant ids 0..31 (Fast DDS: 4; see pdrnav.xml). -->
      <transport_descriptor>
        <transport_id>pdrnav_udpv4_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="pdrnav_secure">
      <rtps>
        <name>pdrnav_secure</name>
        <!-- No builtin transports: the default shared-memory transport would be chosen between
             processes that share /dev/shm (e.g. containers with a shared IPC namespace) and does
             not reach other hosts; UDPv4 only behaves the same everywhere. -->
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>pdrnav_udpv4</transport_id>
        </userTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <participant profile_name="pdrnav_secure_loopback">
      <rtps>
        <name>pdrnav_secure_loopback</name>
        <builtin>
          <!-- Discovery by unicast to the local host (multicast does not go through the
               loopback-only transport). -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>pdrnav_udpv4_loopback</transport_id>
        </userTransports>
        <propertiesPolicy>
          <properties>
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
