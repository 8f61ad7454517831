<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16T14:14:11.540431+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="lot.nod.xml"/>
        <edge-files value="lot.edg.xml"/>
        <connection-files value="lot.con.xml"/>
    </input>

    <output>
        <precision value="4"/>
        <output-file value="lot.net.xml.new"/>
        <output.street-names value="false"/>
    </output>

    <processing>
        <geometry.remove value="false"/>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-internal-links value="true"/>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.5000" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.0000,0.0000" convBoundary="-433.0000,0.0000,93.0000,0.0000" origBoundary="-433.0000,-3.0000,93.0000,3.0000" projParameter="!"/>

    <edge id="approach" from="approach_start" to="entrance" priority="-1" spreadType="center">
        <lane id="approach_0" index="0" speed="1000.0000" length="400.0000" width="3.0000" shape="-433.0000,-1.5000 -33.0000,-1.5000"/>
        <lane id="approach_1" index="1" speed="1000.0000" length="400.0000" width="3.0000" shape="-433.0000,1.5000 -33.0000,1.5000"/>
    </edge>
    <edge id="exit" from="outlet" to="exit_end" priority="-1" spreadType="center">
        <lane id="exit_0" index="0" speed="1000.0000" length="60.0000" width="3.0000" shape="33.0000,-1.5000 93.0000,-1.5000"/>
        <lane id="exit_1" index="1" speed="1000.0000" length="60.0000" width="3.0000" shape="33.0000,1.5000 93.0000,1.5000"/>
    </edge>
    <edge id="lot_aisle" from="entrance" to="outlet" priority="-1" spreadType="center">
        <lane id="lot_aisle_0" index="0" speed="1000.0000" length="66.0000" width="3.0000" shape="-33.0000,-1.5000 33.0000,-1.5000"/>
        <lane id="lot_aisle_1" index="1" speed="1000.0000" length="66.0000" width="3.0000" shape="-33.0000,1.5000 33.0000,1.5000"/>
    </edge>

    <junction id="approach_start" type="dead_end" x="-433.0000" y="0.0000" incLanes="" intLanes="" shape="-433.0000,3.0000 -433.0000,-3.0000" radius="0.0000" customShape="1"/>
    <junction id="entrance" type="priority" x="-33.0000" y="0.0000" incLanes="approach_0 approach_1" intLanes="" shape="-33.0000,3.0000 -33.0000,-3.0000" radius="0.0000" customShape="1">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="exit_end" type="dead_end" x="93.0000" y="0.0000" incLanes="exit_0 exit_1" intLanes="" shape="93.0000,3.0000 93.0000,-3.0000" radius="0.0000" customShape="1"/>
    <junction id="outlet" type="priority" x="33.0000" y="0.0000" incLanes="lot_aisle_0 lot_aisle_1" intLanes="" shape="33.0000,3.0000 33.0000,-3.0000" radius="0.0000" customShape="1">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>

    <connection from="approach" to="lot_aisle" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="approach" to="lot_aisle" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="lot_aisle" to="exit" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="lot_aisle" to="exit" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
