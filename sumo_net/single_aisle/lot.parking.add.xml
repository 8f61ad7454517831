<additional>
    <parkingArea id="pa_aisle_0" lane="lot_aisle_1" startPos="0" endPos="66" roadsideCapacity="0" friendlyPos="true">
        <space x="-31.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-28.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-25.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-22.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-19.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-16.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-13.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-10.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-7.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-4.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="-1.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="1.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="4.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="7.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="10.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="13.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="16.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="19.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="22.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="25.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="28.5" y="7.85" width="3" length="5" angle="180"/>
        <space x="31.5" y="7.85" width="3" length="5" angle="180"/>
    </parkingArea>
    <parkingArea id="pa_aisle_1" lane="lot_aisle_0" startPos="0" endPos="66" roadsideCapacity="0" friendlyPos="true">
        <space x="-31.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-28.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-25.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-22.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-19.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-16.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-13.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-10.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-7.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-4.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="-1.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="1.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="4.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="7.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="10.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="13.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="16.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="19.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="22.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="25.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="28.5" y="-7.85" width="3" length="5" angle="0"/>
        <space x="31.5" y="-7.85" width="3" length="5" angle="0"/>
    </parkingArea>
</additional>
