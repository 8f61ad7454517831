<connections>
    <connection from="approach" to="lot_south" fromLane="0" toLane="0"/>
    <connection from="approach" to="lot_south" fromLane="1" toLane="1"/>
    <connection from="lot_south" to="lot_turn_0" fromLane="0" toLane="0"/>
    <connection from="lot_south" to="lot_turn_0" fromLane="1" toLane="1"/>
    <connection from="lot_turn_0" to="lot_middle" fromLane="0" toLane="0"/>
    <connection from="lot_turn_0" to="lot_middle" fromLane="1" toLane="1"/>
    <connection from="lot_middle" to="lot_turn_1" fromLane="0" toLane="0"/>
    <connection from="lot_middle" to="lot_turn_1" fromLane="1" toLane="1"/>
    <connection from="lot_turn_1" to="lot_north" fromLane="0" toLane="0"/>
    <connection from="lot_turn_1" to="lot_north" fromLane="1" toLane="1"/>
    <connection from="lot_north" to="exit" fromLane="0" toLane="0"/>
    <connection from="lot_north" to="exit" fromLane="1" toLane="1"/>
</connections>
