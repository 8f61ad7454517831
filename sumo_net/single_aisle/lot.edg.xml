<edges>
    <edge id="approach" from="approach_start" to="entrance" numLanes="2" width="3" speed="1000" spreadType="center" shape="-433,0 -33,0"/>
    <edge id="lot_aisle" from="entrance" to="outlet" numLanes="2" width="3" speed="1000" spreadType="center" shape="-33,0 33,0"/>
    <edge id="exit" from="outlet" to="exit_end" numLanes="2" width="3" speed="1000" spreadType="center" shape="33,0 93,0"/>
</edges>
