<additional>
    <parkingArea id="pa_south_0" lane="lot_south_1" startPos="0" endPos="60" roadsideCapacity="0" friendlyPos="true">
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
    </parkingArea>
    <parkingArea id="pa_south_1" lane="lot_south_0" startPos="0" endPos="60" roadsideCapacity="0" friendlyPos="true">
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
    </parkingArea>
    <parkingArea id="pa_middle_0" lane="lot_middle_1" startPos="0" endPos="60" roadsideCapacity="0" friendlyPos="true">
        <space x="-28.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="-25.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="-22.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="-19.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="-16.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="-13.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="-10.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="-7.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="-4.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="-1.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="1.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="4.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="7.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="10.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="13.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="16.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="19.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="22.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="25.5" y="8.15" width="3" length="5" angle="0"/>
        <space x="28.5" y="8.15" width="3" length="5" angle="0"/>
    </parkingArea>
    <parkingArea id="pa_middle_1" lane="lot_middle_0" startPos="0" endPos="60" roadsideCapacity="0" friendlyPos="true">
        <space x="-28.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="-25.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="-22.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="-19.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="-16.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="-13.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="-10.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="-7.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="-4.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="-1.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="1.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="4.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="7.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="10.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="13.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="16.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="19.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="22.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="25.5" y="23.85" width="3" length="5" angle="180"/>
        <space x="28.5" y="23.85" width="3" length="5" angle="180"/>
    </parkingArea>
    <parkingArea id="pa_north_0" lane="lot_north_1" startPos="0" endPos="60" roadsideCapacity="0" friendlyPos="true">
        <space x="-28.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="-25.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="-22.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="-19.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="-16.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="-13.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="-10.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="-7.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="-4.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="-1.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="1.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="4.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="7.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="10.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="13.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="16.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="19.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="22.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="25.5" y="39.85" width="3" length="5" angle="180"/>
        <space x="28.5" y="39.85" width="3" length="5" angle="180"/>
    </parkingArea>
    <parkingArea id="pa_north_1" lane="lot_north_0" startPos="0" endPos="60" roadsideCapacity="0" friendlyPos="true">
        <space x="-28.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="-25.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="-22.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="-19.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="-16.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="-13.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="-10.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="-7.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="-4.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="-1.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="1.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="4.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="7.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="10.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="13.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="16.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="19.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="22.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="25.5" y="24.15" width="3" length="5" angle="0"/>
        <space x="28.5" y="24.15" width="3" length="5" angle="0"/>
    </parkingArea>
</additional>
