<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T17:41:09.896085+00:00 by Eclipse SUMO netconvert 1.28.0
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
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.5000" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.0000,0.0000" convBoundary="-433.0000,0.0000,38.5000,16.0000" origBoundary="-433.0000,-3.0000,38.5000,19.0000" projParameter="!"/>

    <edge id=":entrance_0" function="internal">
        <lane id=":entrance_0_0" index="0" speed="1000.0000" length="0.1000" width="3.0000" shape="-33.0000,-1.5000 -33.0000,-1.5000"/>
        <lane id=":entrance_0_1" index="1" speed="1000.0000" length="0.1000" width="3.0000" shape="-33.0000,1.5000 -33.0000,1.5000"/>
    </edge>
    <edge id=":far_start_0" function="internal">
        <lane id=":far_start_0_0" index="0" speed="1000.0000" length="0.1000" width="3.0000" shape="33.0000,17.5003 33.0000,17.5000"/>
        <lane id=":far_start_0_1" index="1" speed="1000.0000" length="0.1000" width="3.0000" shape="32.9734,14.5002 33.0000,14.5000"/>
    </edge>
    <edge id=":near_end_0" function="internal">
        <lane id=":near_end_0_0" index="0" speed="1000.0000" length="0.1000" width="3.0000" shape="33.0000,-1.5000 33.0000,-1.5003"/>
        <lane id=":near_end_0_1" index="1" speed="1000.0000" length="0.1000" width="3.0000" shape="33.0000,1.5000 32.9734,1.4998"/>
    </edge>
    <edge id=":outlet_0" function="internal">
        <lane id=":outlet_0_0" index="0" speed="1000.0000" length="0.1000" width="3.0000" shape="-33.0000,17.5000 -33.0000,17.5000"/>
        <lane id=":outlet_0_1" index="1" speed="1000.0000" length="0.1000" width="3.0000" shape="-33.0000,14.5000 -33.0000,14.5000"/>
    </edge>

    <edge id="approach" from="approach_start" to="entrance" priority="-1" spreadType="center">
        <lane id="approach_0" index="0" speed="1000.0000" length="400.0000" width="3.0000" shape="-433.0000,-1.5000 -33.0000,-1.5000"/>
        <lane id="approach_1" index="1" speed="1000.0000" length="400.0000" width="3.0000" shape="-433.0000,1.5000 -33.0000,1.5000"/>
    </edge>
    <edge id="exit" from="outlet" to="exit_end" priority="-1" spreadType="center">
        <lane id="exit_0" index="0" speed="1000.0000" length="60.0000" width="3.0000" shape="-33.0000,17.5000 -93.0000,17.5000"/>
        <lane id="exit_1" index="1" speed="1000.0000" length="60.0000" width="3.0000" shape="-33.0000,14.5000 -93.0000,14.5000"/>
    </edge>
    <edge id="lot_far" from="far_start" to="outlet" priority="-1" spreadType="center">
        <lane id="lot_far_0" index="0" speed="1000.0000" length="66.0000" width="3.0000" shape="33.0000,17.5000 -33.0000,17.5000"/>
        <lane id="lot_far_1" index="1" speed="1000.0000" length="66.0000" width="3.0000" shape="33.0000,14.5000 -33.0000,14.5000"/>
    </edge>
    <edge id="lot_near" from="entrance" to="near_end" priority="-1" spreadType="center">
        <lane id="lot_near_0" index="0" speed="1000.0000" length="66.0000" width="3.0000" shape="-33.0000,-1.5000 33.0000,-1.5000"/>
        <lane id="lot_near_1" index="1" speed="1000.0000" length="66.0000" width="3.0000" shape="-33.0000,1.5000 33.0000,1.5000"/>
    </edge>
    <edge id="lot_uturn" from="near_end" to="far_start" priority="-1" spreadType="center" shape="33.0000,0.0000 33.1919,0.0034 33.3837,0.0134 33.5749,0.0301 33.7655,0.0535 33.9551,0.0836 34.1435,0.1202 34.3306,0.1634 34.5160,0.2131 34.6996,0.2692 34.8811,0.3317 35.0603,0.4005 35.2371,0.4755 35.4110,0.5566 35.5821,0.6438 35.7500,0.7369 35.9146,0.8357 36.0756,0.9403 36.2328,1.0504 36.3861,1.1659 36.5353,1.2868 36.6802,1.4127 36.8206,1.5436 36.9564,1.6794 37.0873,1.8198 37.2132,1.9647 37.3341,2.1139 37.4496,2.2672 37.5597,2.4244 37.6643,2.5854 37.7631,2.7500 37.8562,2.9179 37.9434,3.0890 38.0245,3.2629 38.0995,3.4397 38.1683,3.6189 38.2308,3.8004 38.2869,3.9840 38.3366,4.1694 38.3798,4.3565 38.4164,4.5449 38.4465,4.7345 38.4699,4.9251 38.4866,5.1163 38.4966,5.3081 38.5000,5.5000 38.5000,10.5000 38.4966,10.6919 38.4866,10.8837 38.4699,11.0749 38.4465,11.2655 38.4164,11.4551 38.3798,11.6435 38.3366,11.8306 38.2869,12.0160 38.2308,12.1996 38.1683,12.3811 38.0995,12.5603 38.0245,12.7371 37.9434,12.9110 37.8562,13.0821 37.7631,13.2500 37.6643,13.4146 37.5597,13.5756 37.4496,13.7328 37.3341,13.8861 37.2132,14.0353 37.0873,14.1802 36.9564,14.3206 36.8206,14.4564 36.6802,14.5873 36.5353,14.7132 36.3861,14.8341 36.2328,14.9496 36.0756,15.0597 35.9146,15.1643 35.7500,15.2631 35.5821,15.3562 35.4110,15.4434 35.2371,15.5245 35.0603,15.5995 34.8811,15.6683 34.6996,15.7308 34.5160,15.7869 34.3306,15.8366 34.1435,15.8798 33.9551,15.9164 33.7655,15.9465 33.5749,15.9699 33.3837,15.9866 33.1919,15.9966 33.0000,16.0000">
        <lane id="lot_uturn_0" index="0" speed="1000.0000" length="22.3044" width="3.0000" shape="33.0000,-1.5003 33.2443,-1.4957 33.4880,-1.4830 33.7316,-1.4617 33.9745,-1.4319 34.2158,-1.3936 34.4553,-1.3470 34.6936,-1.2920 34.9294,-1.2288 35.1630,-1.1574 35.3942,-1.0778 35.6221,-0.9903 35.8471,-0.8949 36.0687,-0.7915 36.2865,-0.6805 36.4998,-0.5623 36.7093,-0.4365 36.9146,-0.3031 37.1145,-0.1631 37.3097,-0.0160 37.4995,0.1378 37.6837,0.2978 37.8625,0.4645 38.0355,0.6375 38.2022,0.8163 38.3622,1.0005 38.5160,1.1903 38.6631,1.3855 38.8031,1.5854 38.9365,1.7907 39.0623,2.0002 39.1805,2.2135 39.2915,2.4313 39.3949,2.6529 39.4903,2.8779 39.5778,3.1058 39.6574,3.3370 39.7288,3.5706 39.7920,3.8064 39.8470,4.0447 39.8936,4.2842 39.9319,4.5255 39.9617,4.7684 39.9830,5.0120 39.9957,5.2557 40.0000,5.4990 40.0000,10.5010 39.9957,10.7443 39.9830,10.9880 39.9617,11.2316 39.9319,11.4745 39.8936,11.7158 39.8470,11.9553 39.7920,12.1936 39.7288,12.4294 39.6574,12.6630 39.5778,12.8942 39.4903,13.1221 39.3949,13.3471 39.2915,13.5687 39.1805,13.7865 39.0623,13.9998 38.9365,14.2093 38.8031,14.4146 38.6631,14.6145 38.5160,14.8097 38.3622,14.9995 38.2022,15.1837 38.0355,15.3625 37.8625,15.5355 37.6837,15.7022 37.4995,15.8622 37.3097,16.0160 37.1145,16.1631 36.9146,16.3031 36.7093,16.4365 36.4998,16.5623 36.2865,16.6805 36.0687,16.7915 35.8471,16.8949 35.6221,16.9903 35.3942,17.0778 35.1630,17.1574 34.9294,17.2288 34.6936,17.2920 34.4553,17.3470 34.2158,17.3936 33.9745,17.4319 33.7316,17.4617 33.4880,17.4830 33.2443,17.4957 33.0000,17.5003"/>
        <lane id="lot_uturn_1" index="1" speed="1000.0000" length="22.3044" width="3.0000" shape="32.9734,1.4998 33.1395,1.5025 33.2794,1.5098 33.4182,1.5219 33.5565,1.5389 33.6944,1.5608 33.8317,1.5874 33.9676,1.6188 34.1026,1.6550 34.2362,1.6958 34.3680,1.7412 34.4985,1.7913 34.6271,1.8459 34.7533,1.9047 34.8777,1.9681 35.0002,2.0361 35.1199,2.1079 35.2366,2.1837 35.3511,2.2639 35.4625,2.3478 35.5711,2.4358 35.6767,2.5276 35.7787,2.6227 35.8773,2.7213 35.9724,2.8233 36.0642,2.9289 36.1522,3.0375 36.2361,3.1489 36.3163,3.2634 36.3921,3.3801 36.4639,3.4998 36.5319,3.6223 36.5953,3.7467 36.6541,3.8729 36.7087,4.0015 36.7588,4.1320 36.8042,4.2638 36.8450,4.3974 36.8812,4.5324 36.9126,4.6683 36.9392,4.8056 36.9611,4.9435 36.9781,5.0818 36.9902,5.2206 36.9975,5.3605 37.0000,5.5010 37.0000,10.4990 36.9975,10.6395 36.9902,10.7794 36.9781,10.9182 36.9611,11.0565 36.9392,11.1944 36.9126,11.3317 36.8812,11.4676 36.8450,11.6026 36.8042,11.7362 36.7588,11.8680 36.7087,11.9985 36.6541,12.1271 36.5953,12.2533 36.5319,12.3777 36.4639,12.5002 36.3921,12.6199 36.3163,12.7366 36.2361,12.8511 36.1522,12.9625 36.0642,13.0711 35.9724,13.1767 35.8773,13.2787 35.7787,13.3773 35.6767,13.4724 35.5711,13.5642 35.4625,13.6522 35.3511,13.7361 35.2366,13.8163 35.1199,13.8921 35.0002,13.9639 34.8777,14.0319 34.7533,14.0953 34.6271,14.1541 34.4985,14.2087 34.3680,14.2588 34.2362,14.3042 34.1026,14.3450 33.9676,14.3812 33.8317,14.4126 33.6944,14.4392 33.5565,14.4611 33.4182,14.4781 33.2794,14.4902 33.1395,14.4975 32.9734,14.5002"/>
    </edge>

    <junction id="approach_start" type="dead_end" x="-433.0000" y="0.0000" incLanes="" intLanes="" shape="-433.0000,3.0000 -433.0000,-3.0000" radius="0.0000" customShape="1"/>
    <junction id="entrance" type="priority" x="-33.0000" y="0.0000" incLanes="approach_0 approach_1" intLanes=":entrance_0_0 :entrance_0_1" shape="-33.0000,3.0000 -33.0000,-3.0000" radius="0.0000" customShape="1">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="exit_end" type="dead_end" x="-93.0000" y="16.0000" incLanes="exit_0 exit_1" intLanes="" shape="-93.0000,19.0000 -93.0000,13.0000" radius="0.0000" customShape="1"/>
    <junction id="far_start" type="priority" x="33.0000" y="16.0000" incLanes="lot_uturn_0 lot_uturn_1" intLanes=":far_start_0_0 :far_start_0_1" shape="33.0000,19.0000 33.0000,13.0000" radius="0.0000" customShape="1">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="near_end" type="priority" x="33.0000" y="0.0000" incLanes="lot_near_0 lot_near_1" intLanes=":near_end_0_0 :near_end_0_1" shape="33.0000,3.0000 33.0000,-3.0000" radius="0.0000" customShape="1">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="outlet" type="priority" x="-33.0000" y="16.0000" incLanes="lot_far_0 lot_far_1" intLanes=":outlet_0_0 :outlet_0_1" shape="-33.0000,19.0000 -33.0000,13.0000" radius="0.0000" customShape="1">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>

    <connection from="approach" to="lot_near" fromLane="0" toLane="0" via=":entrance_0_0" dir="s" state="M"/>
    <connection from="approach" to="lot_near" fromLane="1" toLane="1" via=":entrance_0_1" dir="s" state="M"/>
    <connection from="lot_far" to="exit" fromLane="0" toLane="0" via=":outlet_0_0" dir="s" state="M"/>
    <connection from="lot_far" to="exit" fromLane="1" toLane="1" via=":outlet_0_1" dir="s" state="M"/>
    <connection from="lot_near" to="lot_uturn" fromLane="0" toLane="0" via=":near_end_0_0" dir="s" state="M"/>
    <connection from="lot_near" to="lot_uturn" fromLane="1" toLane="1" via=":near_end_0_1" dir="s" state="M"/>
    <connection from="lot_uturn" to="lot_far" fromLane="0" toLane="0" via=":far_start_0_0" dir="s" state="M"/>
    <connection from="lot_uturn" to="lot_far" fromLane="1" toLane="1" via=":far_start_0_1" dir="s" state="M"/>

    <connection from=":entrance_0" to="lot_near" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":entrance_0" to="lot_near" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":far_start_0" to="lot_far" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":far_start_0" to="lot_far" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":near_end_0" to="lot_uturn" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":near_end_0" to="lot_uturn" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":outlet_0" to="exit" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":outlet_0" to="exit" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
