<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16 16:17:11.075798 by Eclipse SUMO randomTrips.py v1.28.0
<configuration>
    <net-file value="town.net.xml"/>
    <output-trip-file value="town.trips.xml"/>
    <route-file value="town.rou.xml"/>
    <prefix value="bg"/>
    <fringe-factor value="1"/>
    <seed value="13"/>
    <min-distance value="300.0"/>
    <end value="900.0"/>
    <period value="4.0"/>
</configuration>
-->

<!-- generated on 2026-12-16T16:17:11.063774+00:00 by Eclipse SUMO duarouter 1.28.0
<duarouterConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/duarouterConfiguration.xsd">

    <input>
        <net-file value="town.net.xml"/>
        <route-files value="town.trips.xml"/>
    </input>

    <output>
        <output-file value="town.rou.xml"/>
        <alternatives-output value="NUL"/>
    </output>

    <report>
        <no-warnings value="true"/>
        <ignore-errors value="true"/>
        <no-step-log value="true"/>
    </report>

</duarouterConfiguration>
-->

<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vehicle id="bg0" depart="0.00">
        <route edges="A3A2 A2A1 A1A0 A0B0 B0B1"/>
    </vehicle>
    <vehicle id="bg1" depart="4.00">
        <route edges="A2B2 B2B1 B1B0 B0A0"/>
    </vehicle>
    <vehicle id="bg2" depart="8.00">
        <route edges="C3B3 B3B2 B2A2 A2A3"/>
    </vehicle>
    <vehicle id="bg3" depart="12.00">
        <route edges="C0C1 C1B1 B1B0 B0A0"/>
    </vehicle>
    <vehicle id="bg4" depart="16.00">
        <route edges="A2B2 B2C2 C2D2 D2D1 D1D0"/>
    </vehicle>
    <vehicle id="bg5" depart="20.00">
        <route edges="D0D1 D1D2 D2D3 D3C3 C3B3"/>
    </vehicle>
    <vehicle id="bg6" depart="24.00">
        <route edges="D2D3 D3C3 C3C2 C2C1 C1D1 D1D0 D0C0"/>
    </vehicle>
    <vehicle id="bg7" depart="28.00">
        <route edges="C0D0 D0D1 D1D2 D2D3 D3C3 C3B3"/>
    </vehicle>
    <vehicle id="bg8" depart="32.00">
        <route edges="A2A3 A3B3 B3C3 C3C2 C2C1"/>
    </vehicle>
    <vehicle id="bg9" depart="36.00">
        <route edges="A3B3 B3B2 B2B1 B1B0 B0C0 C0C1"/>
    </vehicle>
    <vehicle id="bg10" depart="40.00">
        <route edges="B0C0 C0C1 C1C2 C2C3 C3B3 B3B2"/>
    </vehicle>
    <vehicle id="bg11" depart="44.00">
        <route edges="A2A3 A3B3 B3C3"/>
    </vehicle>
    <vehicle id="bg12" depart="48.00">
        <route edges="D2D3 D3C3 C3B3 B3B2 B2B1"/>
    </vehicle>
    <vehicle id="bg13" depart="52.00">
        <route edges="A1A0 A0B0 B0B1 B1B2 B2A2 A2A3"/>
    </vehicle>
    <vehicle id="bg14" depart="56.00">
        <route edges="B2B3 B3C3 C3D3 D3D2 D2D1 D1D0"/>
    </vehicle>
    <vehicle id="bg15" depart="60.00">
        <route edges="A3B3 B3C3 C3D3 D3D2 D2D1 D1C1"/>
    </vehicle>
    <vehicle id="bg16" depart="64.00">
        <route edges="B2A2 A2A3 A3B3 B3B2 B2C2 C2D2"/>
    </vehicle>
    <vehicle id="bg17" depart="68.00">
        <route edges="A2A3 A3B3 B3C3 C3C2 C2D2 D2D3 D3C3"/>
    </vehicle>
    <vehicle id="bg18" depart="72.00">
        <route edges="B0A0 A0A1 A1B1 B1C1 C1C2"/>
    </vehicle>
    <vehicle id="bg19" depart="76.00">
        <route edges="B2A2 A2A3 A3B3 B3B2 B2C2 C2D2"/>
    </vehicle>
    <vehicle id="bg20" depart="80.00">
        <route edges="A2B2 B2C2 C2C1"/>
    </vehicle>
    <vehicle id="bg21" depart="84.00">
        <route edges="A2A1 A1B1 B1B0 B0A0"/>
    </vehicle>
    <vehicle id="bg22" depart="88.00">
        <route edges="A1A2 A2B2 B2B1 B1C1 C1D1"/>
    </vehicle>
    <vehicle id="bg23" depart="92.00">
        <route edges="A0B0 B0B1 B1B2 B2B3 B3A3"/>
    </vehicle>
    <vehicle id="bg24" depart="96.00">
        <route edges="A0A1 A1A2 A2A3 A3B3 B3C3 C3D3 D3D2"/>
    </vehicle>
    <vehicle id="bg25" depart="100.00">
        <route edges="A2A1 A1B1 B1B0"/>
    </vehicle>
    <vehicle id="bg26" depart="104.00">
        <route edges="A0A1 A1B1 B1C1"/>
    </vehicle>
    <vehicle id="bg27" depart="108.00">
        <route edges="C0B0 B0A0 A0A1 A1A2 A2A3 A3B3 B3B2"/>
    </vehicle>
    <vehicle id="bg28" depart="112.00">
        <route edges="C2C1 C1B1 B1B0"/>
    </vehicle>
    <vehicle id="bg29" depart="116.00">
        <route edges="D2C2 C2C3 C3B3"/>
    </vehicle>
    <vehicle id="bg30" depart="120.00">
        <route edges="C1C0 C0B0 B0B1 B1B2 B2A2"/>
    </vehicle>
    <vehicle id="bg31" depart="124.00">
        <route edges="A3B3 B3B2 B2B1 B1C1"/>
    </vehicle>
    <vehicle id="bg32" depart="128.00">
        <route edges="A0B0 B0B1 B1B2 B2B3"/>
    </vehicle>
    <vehicle id="bg33" depart="132.00">
        <route edges="A1B1 B1B2 B2B3 B3C3 C3C2"/>
    </vehicle>
    <vehicle id="bg34" depart="136.00">
        <route edges="C1C0 C0B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="bg35" depart="140.00">
        <route edges="B3C3 C3C2 C2C1 C1C0 C0D0"/>
    </vehicle>
    <vehicle id="bg36" depart="144.00">
        <route edges="D1D0 D0C0 C0C1 C1C2 C2B2 B2A2 A2A1"/>
    </vehicle>
    <vehicle id="bg37" depart="148.00">
        <route edges="D0D1 D1C1 C1B1 B1B0 B0A0"/>
    </vehicle>
    <vehicle id="bg38" depart="152.00">
        <route edges="A0B0 B0B1 B1B2 B2A2 A2A3"/>
    </vehicle>
    <vehicle id="bg39" depart="156.00">
        <route edges="A1A0 A0B0 B0C0 C0C1"/>
    </vehicle>
    <vehicle id="bg40" depart="160.00">
        <route edges="A2A3 A3B3 B3C3 C3D3 D3D2 D2D1 D1D0 D0C0"/>
    </vehicle>
    <vehicle id="bg41" depart="164.00">
        <route edges="B1B2 B2C2 C2C1 C1D1 D1D2"/>
    </vehicle>
    <vehicle id="bg42" depart="168.00">
        <route edges="C0D0 D0D1 D1D2 D2C2 C2B2 B2A2 A2A3"/>
    </vehicle>
    <vehicle id="bg43" depart="172.00">
        <route edges="D1D0 D0C0 C0B0 B0A0 A0A1 A1A2 A2B2"/>
    </vehicle>
    <vehicle id="bg44" depart="176.00">
        <route edges="B0A0 A0A1 A1A2 A2B2 B2C2 C2D2"/>
    </vehicle>
    <vehicle id="bg45" depart="180.00">
        <route edges="B3A3 A3A2 A2B2 B2C2 C2C1 C1B1"/>
    </vehicle>
    <vehicle id="bg46" depart="184.00">
        <route edges="D2C2 C2B2 B2A2 A2A1"/>
    </vehicle>
    <vehicle id="bg47" depart="188.00">
        <route edges="A2A3 A3B3 B3B2 B2B1 B1B0 B0C0 C0C1"/>
    </vehicle>
    <vehicle id="bg48" depart="192.00">
        <route edges="B1B0 B0C0 C0D0 D0D1 D1D2 D2D3 D3C3"/>
    </vehicle>
    <vehicle id="bg49" depart="196.00">
        <route edges="C2D2 D2D3 D3C3 C3B3 B3A3 A3A2 A2A1"/>
    </vehicle>
    <vehicle id="bg50" depart="200.00">
        <route edges="C2D2 D2D1 D1D0"/>
    </vehicle>
    <vehicle id="bg51" depart="204.00">
        <route edges="D3D2 D2D1 D1D0 D0C0"/>
    </vehicle>
    <vehicle id="bg52" depart="208.00">
        <route edges="D0D1 D1C1 C1C2 C2D2"/>
    </vehicle>
    <vehicle id="bg53" depart="212.00">
        <route edges="A2A1 A1B1 B1B0"/>
    </vehicle>
    <vehicle id="bg54" depart="216.00">
        <route edges="D3D2 D2C2 C2C3 C3B3 B3B2"/>
    </vehicle>
    <vehicle id="bg55" depart="220.00">
        <route edges="B0C0 C0C1 C1C2 C2C3 C3D3"/>
    </vehicle>
    <vehicle id="bg56" depart="224.00">
        <route edges="B3A3 A3A2 A2A1 A1B1 B1B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="bg57" depart="228.00">
        <route edges="A0B0 B0C0"/>
    </vehicle>
    <vehicle id="bg58" depart="232.00">
        <route edges="B1B2 B2C2 C2D2 D2D1"/>
    </vehicle>
    <vehicle id="bg59" depart="236.00">
        <route edges="D1C1 C1B1 B1B2 B2B3"/>
    </vehicle>
    <vehicle id="bg60" depart="240.00">
        <route edges="B3C3 C3C2 C2B2 B2B1 B1B0 B0C0"/>
    </vehicle>
    <vehicle id="bg61" depart="244.00">
        <route edges="C0C1 C1C2 C2B2 B2A2 A2A3 A3B3"/>
    </vehicle>
    <vehicle id="bg62" depart="248.00">
        <route edges="A3B3 B3C3 C3C2 C2C1 C1B1"/>
    </vehicle>
    <vehicle id="bg63" depart="252.00">
        <route edges="A0B0 B0C0 C0D0 D0D1"/>
    </vehicle>
    <vehicle id="bg64" depart="256.00">
        <route edges="A3A2 A2A1 A1B1"/>
    </vehicle>
    <vehicle id="bg65" depart="260.00">
        <route edges="D1D2 D2C2 C2B2 B2B3 B3C3"/>
    </vehicle>
    <vehicle id="bg66" depart="264.00">
        <route edges="B0A0 A0A1 A1B1 B1C1 C1C2 C2C3 C3B3"/>
    </vehicle>
    <vehicle id="bg67" depart="268.00">
        <route edges="D3C3 C3B3 B3A3 A3A2 A2A1 A1A0 A0B0"/>
    </vehicle>
    <vehicle id="bg68" depart="272.00">
        <route edges="D1D0 D0C0 C0B0 B0A0 A0A1 A1A2 A2A3"/>
    </vehicle>
    <vehicle id="bg69" depart="276.00">
        <route edges="D1C1 C1B1 B1A1 A1A2 A2B2"/>
    </vehicle>
    <vehicle id="bg70" depart="280.00">
        <route edges="D2D1 D1C1 C1B1 B1B0 B0C0"/>
    </vehicle>
    <vehicle id="bg71" depart="284.00">
        <route edges="A0A1 A1A2 A2B2 B2B3 B3A3"/>
    </vehicle>
    <vehicle id="bg72" depart="288.00">
        <route edges="C3C2 C2B2 B2B1 B1C1"/>
    </vehicle>
    <vehicle id="bg73" depart="292.00">
        <route edges="D2C2 C2C3 C3B3"/>
    </vehicle>
    <vehicle id="bg74" depart="296.00">
        <route edges="A1B1 B1C1 C1D1 D1D2 D2C2"/>
    </vehicle>
    <vehicle id="bg75" depart="300.00">
        <route edges="A2A3 A3B3 B3C3 C3C2 C2D2"/>
    </vehicle>
    <vehicle id="bg76" depart="304.00">
        <route edges="C1C0 C0B0 B0B1 B1A1 A1A0"/>
    </vehicle>
    <vehicle id="bg77" depart="308.00">
        <route edges="C0B0 B0B1 B1B2 B2B3 B3C3 C3D3"/>
    </vehicle>
    <vehicle id="bg78" depart="312.00">
        <route edges="D1D2 D2C2 C2B2 B2B1"/>
    </vehicle>
    <vehicle id="bg79" depart="316.00">
        <route edges="D0D1 D1D2 D2C2 C2B2 B2B3 B3C3"/>
    </vehicle>
    <vehicle id="bg80" depart="320.00">
        <route edges="C1B1 B1B2 B2B3"/>
    </vehicle>
    <vehicle id="bg81" depart="324.00">
        <route edges="D2D1 D1C1 C1C2 C2C3 C3B3 B3A3"/>
    </vehicle>
    <vehicle id="bg82" depart="328.00">
        <route edges="B2B3 B3C3 C3C2 C2C1 C1C0 C0D0 D0D1"/>
    </vehicle>
    <vehicle id="bg83" depart="332.00">
        <route edges="C1B1 B1B2 B2C2 C2C3 C3B3"/>
    </vehicle>
    <vehicle id="bg84" depart="336.00">
        <route edges="B1B0 B0C0 C0D0 D0D1 D1D2 D2D3 D3C3"/>
    </vehicle>
    <vehicle id="bg85" depart="340.00">
        <route edges="A3B3 B3C3 C3D3 D3D2 D2D1"/>
    </vehicle>
    <vehicle id="bg86" depart="344.00">
        <route edges="B1B0 B0A0 A0A1 A1A2 A2A3 A3B3"/>
    </vehicle>
    <vehicle id="bg87" depart="348.00">
        <route edges="D3C3 C3B3 B3A3 A3A2 A2A1 A1B1"/>
    </vehicle>
    <vehicle id="bg88" depart="352.00">
        <route edges="B0A0 A0A1 A1A2 A2B2"/>
    </vehicle>
    <vehicle id="bg89" depart="356.00">
        <route edges="A0A1 A1A2 A2B2 B2C2 C2C3"/>
    </vehicle>
    <vehicle id="bg90" depart="360.00">
        <route edges="C2C3 C3D3 D3D2 D2D1 D1D0 D0C0"/>
    </vehicle>
    <vehicle id="bg91" depart="364.00">
        <route edges="D1C1 C1B1 B1A1 A1A2 A2B2"/>
    </vehicle>
    <vehicle id="bg92" depart="368.00">
        <route edges="A1A0 A0B0 B0C0 C0C1 C1C2"/>
    </vehicle>
    <vehicle id="bg93" depart="372.00">
        <route edges="C3D3 D3D2 D2C2 C2C3 C3B3 B3A3 A3A2"/>
    </vehicle>
    <vehicle id="bg94" depart="376.00">
        <route edges="C0D0 D0D1 D1D2 D2C2"/>
    </vehicle>
    <vehicle id="bg95" depart="380.00">
        <route edges="B1A1 A1A2 A2B2 B2C2 C2D2"/>
    </vehicle>
    <vehicle id="bg96" depart="384.00">
        <route edges="A2B2 B2C2 C2D2 D2D1 D1D0"/>
    </vehicle>
    <vehicle id="bg97" depart="388.00">
        <route edges="D3C3 C3B3 B3B2 B2B1 B1B0 B0C0"/>
    </vehicle>
    <vehicle id="bg98" depart="392.00">
        <route edges="D0C0 C0B0 B0A0"/>
    </vehicle>
    <vehicle id="bg99" depart="396.00">
        <route edges="B3A3 A3A2 A2A1"/>
    </vehicle>
    <vehicle id="bg100" depart="400.00">
        <route edges="B2C2 C2D2"/>
    </vehicle>
    <vehicle id="bg101" depart="404.00">
        <route edges="B0B1 B1B2"/>
    </vehicle>
    <vehicle id="bg102" depart="408.00">
        <route edges="D1D2 D2C2 C2B2 B2A2 A2A1 A1B1"/>
    </vehicle>
    <vehicle id="bg103" depart="412.00">
        <route edges="A1B1 B1C1 C1D1 D1D0 D0C0"/>
    </vehicle>
    <vehicle id="bg104" depart="416.00">
        <route edges="D0D1 D1D2 D2D3 D3C3 C3B3 B3A3"/>
    </vehicle>
    <vehicle id="bg105" depart="420.00">
        <route edges="B0B1 B1A1 A1A2 A2B2"/>
    </vehicle>
    <vehicle id="bg106" depart="424.00">
        <route edges="D2C2 C2B2 B2B1 B1B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="bg107" depart="428.00">
        <route edges="C3B3 B3A3 A3A2 A2A1"/>
    </vehicle>
    <vehicle id="bg108" depart="432.00">
        <route edges="C3B3 B3B2 B2C2 C2C1 C1B1"/>
    </vehicle>
    <vehicle id="bg109" depart="436.00">
        <route edges="C1D1 D1D2 D2D3"/>
    </vehicle>
    <vehicle id="bg110" depart="440.00">
        <route edges="A0A1 A1A2 A2A3 A3B3 B3C3 C3D3"/>
    </vehicle>
    <vehicle id="bg111" depart="444.00">
        <route edges="B1A1 A1A0 A0B0 B0C0 C0D0"/>
    </vehicle>
    <vehicle id="bg112" depart="448.00">
        <route edges="C3D3 D3D2 D2C2 C2C3 C3B3 B3A3"/>
    </vehicle>
    <vehicle id="bg113" depart="452.00">
        <route edges="C0C1 C1C2 C2B2 B2B3 B3C3 C3C2"/>
    </vehicle>
    <vehicle id="bg114" depart="456.00">
        <route edges="C0D0 D0D1 D1D2 D2C2 C2B2 B2A2 A2A3 A3B3"/>
    </vehicle>
    <vehicle id="bg115" depart="460.00">
        <route edges="B0B1 B1B2 B2C2"/>
    </vehicle>
    <vehicle id="bg116" depart="464.00">
        <route edges="A1A0 A0B0 B0B1 B1C1"/>
    </vehicle>
    <vehicle id="bg117" depart="468.00">
        <route edges="D1C1 C1B1 B1A1 A1A2 A2B2"/>
    </vehicle>
    <vehicle id="bg118" depart="472.00">
        <route edges="C1B1 B1A1 A1A0"/>
    </vehicle>
    <vehicle id="bg119" depart="476.00">
        <route edges="B2B3 B3C3 C3D3 D3D2 D2D1 D1D0 D0C0"/>
    </vehicle>
    <vehicle id="bg120" depart="480.00">
        <route edges="C3B3 B3B2 B2C2 C2C1 C1B1"/>
    </vehicle>
    <vehicle id="bg121" depart="484.00">
        <route edges="B2C2 C2C1 C1B1 B1A1 A1A0 A0B0"/>
    </vehicle>
    <vehicle id="bg122" depart="488.00">
        <route edges="C2C3 C3B3 B3A3"/>
    </vehicle>
    <vehicle id="bg123" depart="492.00">
        <route edges="B2B3 B3C3 C3D3 D3D2 D2D1 D1D0"/>
    </vehicle>
    <vehicle id="bg124" depart="496.00">
        <route edges="A2A3 A3B3 B3C3 C3C2 C2D2 D2D3 D3C3"/>
    </vehicle>
    <vehicle id="bg125" depart="500.00">
        <route edges="A1B1 B1C1 C1D1 D1D2 D2D3 D3C3"/>
    </vehicle>
    <vehicle id="bg126" depart="504.00">
        <route edges="C1C0 C0B0 B0B1 B1B2 B2B3 B3A3"/>
    </vehicle>
    <vehicle id="bg127" depart="508.00">
        <route edges="D2D1 D1D0 D0C0 C0B0"/>
    </vehicle>
    <vehicle id="bg128" depart="512.00">
        <route edges="C0B0 B0B1 B1A1 A1A0"/>
    </vehicle>
    <vehicle id="bg129" depart="516.00">
        <route edges="B2C2 C2D2 D2D1"/>
    </vehicle>
    <vehicle id="bg130" depart="520.00">
        <route edges="D1D0 D0C0 C0C1 C1C2 C2C3 C3B3 B3B2"/>
    </vehicle>
    <vehicle id="bg131" depart="524.00">
        <route edges="A0B0 B0C0 C0D0 D0D1"/>
    </vehicle>
    <vehicle id="bg132" depart="528.00">
        <route edges="A2B2 B2C2 C2D2 D2D1 D1D0 D0C0"/>
    </vehicle>
    <vehicle id="bg133" depart="532.00">
        <route edges="C2D2 D2D1 D1D0 D0C0 C0B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="bg134" depart="536.00">
        <route edges="B3B2 B2A2 A2A1"/>
    </vehicle>
    <vehicle id="bg135" depart="540.00">
        <route edges="C2D2 D2D1 D1C1 C1B1 B1A1 A1A2"/>
    </vehicle>
    <vehicle id="bg136" depart="544.00">
        <route edges="C0C1 C1C2 C2C3 C3B3 B3A3 A3A2"/>
    </vehicle>
    <vehicle id="bg137" depart="548.00">
        <route edges="C1B1 B1A1 A1A0"/>
    </vehicle>
    <vehicle id="bg138" depart="552.00">
        <route edges="A0B0 B0C0 C0C1 C1C2"/>
    </vehicle>
    <vehicle id="bg139" depart="556.00">
        <route edges="A2A3 A3B3 B3B2 B2B1 B1C1 C1D1"/>
    </vehicle>
    <vehicle id="bg140" depart="560.00">
        <route edges="C1D1 D1D2 D2D3 D3C3 C3B3 B3A3 A3A2"/>
    </vehicle>
    <vehicle id="bg141" depart="564.00">
        <route edges="C0C1 C1C2 C2C3 C3D3"/>
    </vehicle>
    <vehicle id="bg142" depart="568.00">
        <route edges="A1A2 A2B2 B2C2 C2D2"/>
    </vehicle>
    <vehicle id="bg143" depart="572.00">
        <route edges="C0B0 B0B1 B1B2 B2B3 B3A3 A3A2"/>
    </vehicle>
    <vehicle id="bg144" depart="576.00">
        <route edges="B1B0 B0C0 C0C1 C1C2 C2C3 C3B3 B3A3"/>
    </vehicle>
    <vehicle id="bg145" depart="580.00">
        <route edges="C3C2 C2B2 B2A2 A2A1"/>
    </vehicle>
    <vehicle id="bg146" depart="584.00">
        <route edges="B3A3 A3A2 A2A1 A1A0 A0B0 B0B1"/>
    </vehicle>
    <vehicle id="bg147" depart="588.00">
        <route edges="B0C0 C0C1 C1C2 C2D2"/>
    </vehicle>
    <vehicle id="bg148" depart="592.00">
        <route edges="B3B2 B2B1 B1B0 B0A0"/>
    </vehicle>
    <vehicle id="bg149" depart="596.00">
        <route edges="A0A1 A1A2 A2A3 A3B3 B3C3 C3D3"/>
    </vehicle>
    <vehicle id="bg150" depart="600.00">
        <route edges="B0B1 B1B2 B2B3 B3A3"/>
    </vehicle>
    <vehicle id="bg151" depart="604.00">
        <route edges="C2C3 C3B3 B3B2 B2B1 B1A1"/>
    </vehicle>
    <vehicle id="bg152" depart="608.00">
        <route edges="A2A3 A3B3 B3B2 B2B1 B1C1 C1D1 D1D2"/>
    </vehicle>
    <vehicle id="bg153" depart="612.00">
        <route edges="D1D2 D2C2 C2B2 B2A2 A2A1"/>
    </vehicle>
    <vehicle id="bg154" depart="616.00">
        <route edges="A3A2 A2B2 B2C2 C2C1 C1B1"/>
    </vehicle>
    <vehicle id="bg155" depart="620.00">
        <route edges="D1D2 D2D3 D3C3 C3B3 B3B2"/>
    </vehicle>
    <vehicle id="bg156" depart="624.00">
        <route edges="B1C1 C1C2 C2C3 C3B3"/>
    </vehicle>
    <vehicle id="bg157" depart="628.00">
        <route edges="B1C1 C1D1 D1D2"/>
    </vehicle>
    <vehicle id="bg158" depart="632.00">
        <route edges="C3C2 C2C1 C1D1 D1D0"/>
    </vehicle>
    <vehicle id="bg159" depart="636.00">
        <route edges="D2D3 D3C3 C3B3 B3A3 A3A2 A2B2"/>
    </vehicle>
    <vehicle id="bg160" depart="640.00">
        <route edges="C1B1 B1A1 A1A2"/>
    </vehicle>
    <vehicle id="bg161" depart="644.00">
        <route edges="A3B3 B3C3 C3C2 C2C1 C1B1"/>
    </vehicle>
    <vehicle id="bg162" depart="648.00">
        <route edges="B2B1 B1A1 A1A0"/>
    </vehicle>
    <vehicle id="bg163" depart="652.00">
        <route edges="B1B0 B0C0 C0D0 D0D1 D1D2 D2D3 D3C3"/>
    </vehicle>
    <vehicle id="bg164" depart="656.00">
        <route edges="B3B2 B2C2 C2C1"/>
    </vehicle>
    <vehicle id="bg165" depart="660.00">
        <route edges="C1C2 C2B2 B2B1 B1B0 B0A0"/>
    </vehicle>
    <vehicle id="bg166" depart="664.00">
        <route edges="A2A1 A1B1 B1C1 C1C2"/>
    </vehicle>
    <vehicle id="bg167" depart="668.00">
        <route edges="C2C1 C1C0 C0B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="bg168" depart="672.00">
        <route edges="D2D3 D3C3 C3B3 B3B2 B2B1 B1B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="bg169" depart="676.00">
        <route edges="D0C0 C0C1 C1C2 C2C3 C3B3"/>
    </vehicle>
    <vehicle id="bg170" depart="680.00">
        <route edges="D2C2 C2B2 B2A2 A2A3"/>
    </vehicle>
    <vehicle id="bg171" depart="684.00">
        <route edges="D3C3 C3B3 B3A3 A3A2 A2A1 A1A0"/>
    </vehicle>
    <vehicle id="bg172" depart="688.00">
        <route edges="A2B2 B2B3 B3C3 C3C2"/>
    </vehicle>
    <vehicle id="bg173" depart="692.00">
        <route edges="C3C2 C2C1"/>
    </vehicle>
    <vehicle id="bg174" depart="696.00">
        <route edges="B0B1 B1C1 C1D1 D1D0"/>
    </vehicle>
    <vehicle id="bg175" depart="700.00">
        <route edges="C0B0 B0A0 A0A1 A1A2 A2A3 A3B3"/>
    </vehicle>
    <vehicle id="bg176" depart="704.00">
        <route edges="A1B1 B1C1 C1C2 C2C3 C3D3 D3D2"/>
    </vehicle>
    <vehicle id="bg177" depart="708.00">
        <route edges="B2A2 A2A1 A1B1 B1C1 C1D1 D1D2"/>
    </vehicle>
    <vehicle id="bg178" depart="712.00">
        <route edges="C1D1 D1D0 D0C0 C0B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="bg179" depart="716.00">
        <route edges="A1A2 A2B2 B2C2 C2C3 C3B3"/>
    </vehicle>
    <vehicle id="bg180" depart="720.00">
        <route edges="D1D0 D0C0 C0B0 B0B1 B1B2 B2B3 B3A3"/>
    </vehicle>
    <vehicle id="bg181" depart="724.00">
        <route edges="B1B0 B0C0 C0D0"/>
    </vehicle>
    <vehicle id="bg182" depart="728.00">
        <route edges="A1A2 A2B2 B2C2"/>
    </vehicle>
    <vehicle id="bg183" depart="732.00">
        <route edges="C2B2 B2B1 B1C1 C1D1 D1D0"/>
    </vehicle>
    <vehicle id="bg184" depart="736.00">
        <route edges="A2A1 A1B1 B1C1 C1D1 D1D2"/>
    </vehicle>
    <vehicle id="bg185" depart="740.00">
        <route edges="C0B0 B0B1 B1B2 B2A2 A2A1"/>
    </vehicle>
    <vehicle id="bg186" depart="744.00">
        <route edges="B1B0 B0C0 C0C1 C1C2 C2C3"/>
    </vehicle>
    <vehicle id="bg187" depart="748.00">
        <route edges="A2A3 A3B3 B3C3 C3D3 D3D2 D2D1 D1C1"/>
    </vehicle>
    <vehicle id="bg188" depart="752.00">
        <route edges="B1C1 C1C0 C0D0 D0D1"/>
    </vehicle>
    <vehicle id="bg189" depart="756.00">
        <route edges="B2B3 B3C3 C3C2 C2C1 C1C0 C0B0"/>
    </vehicle>
    <vehicle id="bg190" depart="760.00">
        <route edges="D2D3 D3C3 C3B3 B3A3 A3A2 A2A1"/>
    </vehicle>
    <vehicle id="bg191" depart="764.00">
        <route edges="B0A0 A0A1 A1B1 B1C1 C1D1 D1D2 D2C2"/>
    </vehicle>
    <vehicle id="bg192" depart="768.00">
        <route edges="D1D0 D0C0 C0B0 B0A0 A0A1 A1B1"/>
    </vehicle>
    <vehicle id="bg193" depart="772.00">
        <route edges="C2D2 D2D3 D3C3 C3B3 B3A3 A3A2 A2A1"/>
    </vehicle>
    <vehicle id="bg194" depart="776.00">
        <route edges="D1C1 C1B1 B1B2 B2B3"/>
    </vehicle>
    <vehicle id="bg195" depart="780.00">
        <route edges="B3C3 C3C2 C2C1 C1C0 C0B0"/>
    </vehicle>
    <vehicle id="bg196" depart="784.00">
        <route edges="A3B3 B3C3 C3C2 C2C1 C1B1"/>
    </vehicle>
    <vehicle id="bg197" depart="788.00">
        <route edges="D1D0 D0C0 C0B0 B0B1 B1B2 B2B3 B3A3"/>
    </vehicle>
    <vehicle id="bg198" depart="792.00">
        <route edges="A3B3 B3B2 B2B1 B1A1"/>
    </vehicle>
    <vehicle id="bg199" depart="796.00">
        <route edges="D1C1 C1C2 C2D2 D2D3 D3C3"/>
    </vehicle>
    <vehicle id="bg200" depart="800.00">
        <route edges="B1C1 C1D1 D1D0"/>
    </vehicle>
    <vehicle id="bg201" depart="804.00">
        <route edges="B0C0 C0C1 C1C2 C2C3 C3B3 B3A3 A3A2"/>
    </vehicle>
    <vehicle id="bg202" depart="808.00">
        <route edges="B3B2 B2B1 B1C1"/>
    </vehicle>
    <vehicle id="bg203" depart="812.00">
        <route edges="B0C0 C0C1 C1C2 C2C3 C3B3 B3A3 A3A2"/>
    </vehicle>
    <vehicle id="bg204" depart="816.00">
        <route edges="B0B1 B1A1 A1A2"/>
    </vehicle>
    <vehicle id="bg205" depart="820.00">
        <route edges="D0D1 D1C1 C1B1 B1B0 B0A0 A0A1"/>
    </vehicle>
    <vehicle id="bg206" depart="824.00">
        <route edges="A3B3 B3C3 C3C2"/>
    </vehicle>
    <vehicle id="bg207" depart="828.00">
        <route edges="B2B3 B3C3 C3D3"/>
    </vehicle>
    <vehicle id="bg208" depart="832.00">
        <route edges="B3A3 A3A2 A2A1 A1B1 B1B0"/>
    </vehicle>
    <vehicle id="bg209" depart="836.00">
        <route edges="D1D2 D2C2 C2C1 C1B1"/>
    </vehicle>
    <vehicle id="bg210" depart="840.00">
        <route edges="B0C0 C0D0 D0D1 D1D2 D2C2"/>
    </vehicle>
    <vehicle id="bg211" depart="844.00">
        <route edges="B3C3 C3C2 C2C1 C1C0"/>
    </vehicle>
    <vehicle id="bg212" depart="848.00">
        <route edges="B3B2 B2B1 B1C1 C1D1 D1D0"/>
    </vehicle>
    <vehicle id="bg213" depart="852.00">
        <route edges="C3B3 B3A3"/>
    </vehicle>
    <vehicle id="bg214" depart="856.00">
        <route edges="B2A2 A2A3 A3B3 B3C3 C3D3"/>
    </vehicle>
    <vehicle id="bg215" depart="860.00">
        <route edges="B0C0 C0C1 C1B1 B1A1 A1A2 A2B2"/>
    </vehicle>
    <vehicle id="bg216" depart="864.00">
        <route edges="D2D1 D1C1 C1C0 C0D0"/>
    </vehicle>
    <vehicle id="bg217" depart="868.00">
        <route edges="B2C2 C2D2 D2D1 D1D0 D0C0"/>
    </vehicle>
    <vehicle id="bg218" depart="872.00">
        <route edges="D2D3 D3C3 C3B3 B3B2 B2B1"/>
    </vehicle>
    <vehicle id="bg219" depart="876.00">
        <route edges="C2B2 B2A2 A2A1 A1A0"/>
    </vehicle>
    <vehicle id="bg220" depart="880.00">
        <route edges="B3C3 C3C2 C2C1 C1C0 C0B0"/>
    </vehicle>
    <vehicle id="bg221" depart="884.00">
        <route edges="A1A2 A2B2 B2C2"/>
    </vehicle>
    <vehicle id="bg222" depart="888.00">
        <route edges="B0B1 B1B2 B2B3 B3C3 C3D3"/>
    </vehicle>
    <vehicle id="bg223" depart="892.00">
        <route edges="B0A0 A0A1 A1B1 B1B0 B0C0 C0D0"/>
    </vehicle>
    <vehicle id="bg224" depart="896.00">
        <route edges="A0A1 A1A2 A2A3 A3B3 B3B2"/>
    </vehicle>
</routes>
