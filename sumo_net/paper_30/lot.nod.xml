<nodes>
    <node id="approach_start" x="-433" y="0" type="priority" radius="0" shape="-433,3 -433,-3"/>
    <node id="entrance" x="-33" y="0" type="priority" radius="0" shape="-33,3 -33,-3"/>
    <node id="near_end" x="57" y="0" type="priority" radius="0" shape="57,3 57,-3"/>
    <node id="far_start" x="57" y="16" type="priority" radius="0" shape="57,19 57,13"/>
    <node id="outlet" x="-33" y="16" type="priority" radius="0" shape="-33,19 -33,13"/>
    <node id="exit_end" x="-93" y="16" type="priority" radius="0" shape="-93,19 -93,13"/>
</nodes>
