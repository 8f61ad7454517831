<nodes>
    <node id="approach_start" x="-433" y="0" type="priority" radius="0" shape="-433,3 -433,-3"/>
    <node id="entrance" x="-33" y="0" type="priority" radius="0" shape="-33,3 -33,-3"/>
    <node id="outlet" x="33" y="0" type="priority" radius="0" shape="33,3 33,-3"/>
    <node id="exit_end" x="93" y="0" type="priority" radius="0" shape="93,3 93,-3"/>
</nodes>
