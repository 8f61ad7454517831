<connections>
    <connection from="approach" to="lot_near" fromLane="0" toLane="0"/>
    <connection from="approach" to="lot_near" fromLane="1" toLane="1"/>
    <connection from="lot_near" to="lot_turn_0" fromLane="0" toLane="0"/>
    <connection from="lot_near" to="lot_turn_0" fromLane="1" toLane="1"/>
    <connection from="lot_turn_0" to="lot_far" fromLane="0" toLane="0"/>
    <connection from="lot_turn_0" to="lot_far" fromLane="1" toLane="1"/>
    <connection from="lot_far" to="exit" fromLane="0" toLane="0"/>
    <connection from="lot_far" to="exit" fromLane="1" toLane="1"/>
</connections>
