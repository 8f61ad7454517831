<additional>
    <vType id="fleet" vClass="passenger" length="4.7" width="2" minGap="2.5" maxSpeed="4" accel="2.6" decel="4.5" sigma="0" speedFactor="1" speedDev="0" color="0.2,0.5,1"/>
    <vType id="fleet_placed" vClass="passenger" length="4.7" width="2" minGap="2.5" maxSpeed="1000" accel="10000" decel="10000" emergencyDecel="10000" apparentDecel="10000" sigma="0" speedFactor="1" speedDev="0" actionStepLength="1" collisionMinGapFactor="0" color="1,0.6,0"/>
    <route id="fleet_through" edges="approach lot_near lot_turn_0 lot_far exit"/>
</additional>
