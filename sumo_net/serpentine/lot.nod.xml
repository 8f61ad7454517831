<nodes>
    <node id="approach_start" x="-430" y="0" type="priority" radius="0" shape="-430,3 -430,-3"/>
    <node id="entrance" x="-30" y="0" type="priority" radius="0" shape="-30,3 -30,-3"/>
    <node id="south_end" x="30" y="0" type="priority" radius="0" shape="30,3 30,-3"/>
    <node id="middle_start" x="30" y="16" type="priority" radius="0" shape="30,19 30,13"/>
    <node id="middle_end" x="-30" y="16" type="priority" radius="0" shape="-30,19 -30,13"/>
    <node id="north_start" x="-30" y="32" type="priority" radius="0" shape="-30,35 -30,29"/>
    <node id="outlet" x="30" y="32" type="priority" radius="0" shape="30,35 30,29"/>
    <node id="exit_end" x="90" y="32" type="priority" radius="0" shape="90,35 90,29"/>
</nodes>
