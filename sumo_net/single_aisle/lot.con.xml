<connections>
    <connection from="approach" to="lot_aisle" fromLane="0" toLane="0"/>
    <connection from="approach" to="lot_aisle" fromLane="1" toLane="1"/>
    <connection from="lot_aisle" to="exit" fromLane="0" toLane="0"/>
    <connection from="lot_aisle" to="exit" fromLane="1" toLane="1"/>
</connections>
