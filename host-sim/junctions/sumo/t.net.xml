<?xml version="1.0" encoding="UTF-8"?>


<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="100.00,100.00" convBoundary="0.00,0.00,200.00,100.00" origBoundary="-100.00,-100.00,100.00,0.00" projParameter="!"/>

    <edge id=":c_0" function="internal">
        <lane id=":c_0_0" index="0" speed="13.89" length="18.40" shape="109.20,101.60 90.80,101.60"/>
    </edge>
    <edge id=":c_1" function="internal">
        <lane id=":c_1_0" index="0" speed="8.81" length="4.77" shape="109.20,101.60 104.47,100.92"/>
    </edge>
    <edge id=":c_6" function="internal">
        <lane id=":c_6_0" index="0" speed="8.81" length="12.64" shape="104.47,100.92 101.10,98.90 99.08,95.53 98.40,90.80"/>
    </edge>
    <edge id=":c_2" function="internal">
        <lane id=":c_2_0" index="0" speed="7.48" length="12.26" shape="101.60,90.80 102.08,94.13 103.50,96.50 105.87,97.93 109.20,98.40"/>
    </edge>
    <edge id=":c_3" function="internal">
        <lane id=":c_3_0" index="0" speed="8.81" length="17.42" shape="101.60,90.80 100.92,95.53 98.90,98.90 95.53,100.92 90.80,101.60"/>
    </edge>
    <edge id=":c_4" function="internal">
        <lane id=":c_4_0" index="0" speed="7.48" length="12.26" shape="90.80,98.40 94.13,97.92 96.50,96.50 97.93,94.13 98.40,90.80"/>
    </edge>
    <edge id=":c_5" function="internal">
        <lane id=":c_5_0" index="0" speed="13.89" length="18.40" shape="90.80,98.40 109.20,98.40"/>
    </edge>

    <edge id="ein" from="e" to="c" priority="-1">
        <lane id="ein_0" index="0" speed="13.89" length="90.80" shape="200.00,101.60 109.20,101.60"/>
    </edge>
    <edge id="eout" from="c" to="e" priority="-1">
        <lane id="eout_0" index="0" speed="13.89" length="90.80" shape="109.20,98.40 200.00,98.40"/>
    </edge>
    <edge id="sin" from="s" to="c" priority="-1">
        <lane id="sin_0" index="0" speed="13.89" length="90.80" shape="101.60,0.00 101.60,90.80"/>
    </edge>
    <edge id="sout" from="c" to="s" priority="-1">
        <lane id="sout_0" index="0" speed="13.89" length="90.80" shape="98.40,90.80 98.40,0.00"/>
    </edge>
    <edge id="win" from="w" to="c" priority="-1">
        <lane id="win_0" index="0" speed="13.89" length="90.80" shape="0.00,98.40 90.80,98.40"/>
    </edge>
    <edge id="wout" from="c" to="w" priority="-1">
        <lane id="wout_0" index="0" speed="13.89" length="90.80" shape="90.80,101.60 0.00,101.60"/>
    </edge>

    <junction id="c" type="priority" x="100.00" y="100.00" incLanes="ein_0 sin_0 win_0" intLanes=":c_0_0 :c_6_0 :c_2_0 :c_3_0 :c_4_0 :c_5_0" shape="109.20,103.20 109.20,96.80 105.87,96.13 104.70,95.30 103.87,94.13 103.37,92.63 103.20,90.80 96.80,90.80 96.13,94.13 95.30,95.30 94.13,96.13 92.63,96.63 90.80,96.80 90.80,103.20" radius="6.00">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="e" type="dead_end" x="200.00" y="100.00" incLanes="eout_0" intLanes="" shape="200.00,100.00 200.00,96.80 200.00,100.00"/>
    <junction id="s" type="dead_end" x="100.00" y="0.00" incLanes="sout_0" intLanes="" shape="100.00,0.00 96.80,0.00 100.00,0.00"/>
    <junction id="w" type="dead_end" x="0.00" y="100.00" incLanes="wout_0" intLanes="" shape="0.00,100.00 0.00,103.20 0.00,100.00"/>

    <junction id=":c_6_0" type="internal" x="104.47" y="100.92" incLanes=":c_1_0 win_0" intLanes=":c_3_0 :c_4_0 :c_5_0"/>

    <connection from="ein" to="wout" fromLane="0" toLane="0" via=":c_0_0" dir="s" state="M"/>
    <connection from="ein" to="sout" fromLane="0" toLane="0" via=":c_1_0" dir="l" state="m"/>
    <connection from="sin" to="eout" fromLane="0" toLane="0" via=":c_2_0" dir="r" state="m"/>
    <connection from="sin" to="wout" fromLane="0" toLane="0" via=":c_3_0" dir="l" state="m"/>
    <connection from="win" to="sout" fromLane="0" toLane="0" via=":c_4_0" dir="r" state="M"/>
    <connection from="win" to="eout" fromLane="0" toLane="0" via=":c_5_0" dir="s" state="M"/>

    <connection from=":c_0" to="wout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_1" to="sout" fromLane="0" toLane="0" via=":c_6_0" dir="l" state="m"/>
    <connection from=":c_6" to="sout" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":c_2" to="eout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_3" to="wout" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":c_4" to="sout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_5" to="eout" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
