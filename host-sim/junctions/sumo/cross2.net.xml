<?xml version="1.0" encoding="UTF-8"?>


<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="100.00,100.00" convBoundary="0.00,0.00,200.00,200.00" origBoundary="-100.00,-100.00,100.00,100.00" projParameter="!"/>

    <edge id=":c_0" function="internal">
        <lane id=":c_0_0" index="0" speed="7.48" length="12.26" shape="95.20,112.40 94.72,109.08 93.30,106.70 90.93,105.28 87.60,104.80"/>
    </edge>
    <edge id=":c_1" function="internal">
        <lane id=":c_1_0" index="0" speed="13.89" length="24.80" shape="95.20,112.40 95.20,87.60"/>
    </edge>
    <edge id=":c_2" function="internal">
        <lane id=":c_2_0" index="0" speed="9.96" length="11.45" shape="98.40,112.40 99.28,106.28 101.90,101.90 102.04,101.82"/>
    </edge>
    <edge id=":c_12" function="internal">
        <lane id=":c_12_0" index="0" speed="9.96" length="11.13" shape="102.04,101.82 106.28,99.28 112.40,98.40"/>
    </edge>
    <edge id=":c_3" function="internal">
        <lane id=":c_3_0" index="0" speed="7.48" length="12.26" shape="112.40,104.80 109.08,105.28 106.70,106.70 105.28,109.07 104.80,112.40"/>
    </edge>
    <edge id=":c_4" function="internal">
        <lane id=":c_4_0" index="0" speed="13.89" length="24.80" shape="112.40,104.80 87.60,104.80"/>
    </edge>
    <edge id=":c_5" function="internal">
        <lane id=":c_5_0" index="0" speed="9.96" length="22.58" shape="112.40,101.60 106.28,100.72 101.90,98.10 99.28,93.72 98.40,87.60"/>
    </edge>
    <edge id=":c_6" function="internal">
        <lane id=":c_6_0" index="0" speed="7.48" length="12.26" shape="104.80,87.60 105.28,90.92 106.70,93.30 109.07,94.72 112.40,95.20"/>
    </edge>
    <edge id=":c_7" function="internal">
        <lane id=":c_7_0" index="0" speed="13.89" length="24.80" shape="104.80,87.60 104.80,112.40"/>
    </edge>
    <edge id=":c_8" function="internal">
        <lane id=":c_8_0" index="0" speed="9.96" length="11.45" shape="101.60,87.60 100.72,93.72 98.10,98.10 97.96,98.18"/>
    </edge>
    <edge id=":c_13" function="internal">
        <lane id=":c_13_0" index="0" speed="9.96" length="11.13" shape="97.96,98.18 93.72,100.72 87.60,101.60"/>
    </edge>
    <edge id=":c_9" function="internal">
        <lane id=":c_9_0" index="0" speed="7.48" length="12.26" shape="87.60,95.20 90.92,94.72 93.30,93.30 94.72,90.93 95.20,87.60"/>
    </edge>
    <edge id=":c_10" function="internal">
        <lane id=":c_10_0" index="0" speed="13.89" length="24.80" shape="87.60,95.20 112.40,95.20"/>
    </edge>
    <edge id=":c_11" function="internal">
        <lane id=":c_11_0" index="0" speed="9.96" length="22.58" shape="87.60,98.40 93.72,99.28 98.10,101.90 100.72,106.28 101.60,112.40"/>
    </edge>

    <edge id="ein" from="e" to="c" priority="-1">
        <lane id="ein_0" index="0" speed="13.89" length="87.60" shape="200.00,104.80 112.40,104.80"/>
        <lane id="ein_1" index="1" speed="13.89" length="87.60" shape="200.00,101.60 112.40,101.60"/>
    </edge>
    <edge id="eout" from="c" to="e" priority="-1">
        <lane id="eout_0" index="0" speed="13.89" length="87.60" shape="112.40,95.20 200.00,95.20"/>
        <lane id="eout_1" index="1" speed="13.89" length="87.60" shape="112.40,98.40 200.00,98.40"/>
    </edge>
    <edge id="nin" from="n" to="c" priority="-1">
        <lane id="nin_0" index="0" speed="13.89" length="87.60" shape="95.20,200.00 95.20,112.40"/>
        <lane id="nin_1" index="1" speed="13.89" length="87.60" shape="98.40,200.00 98.40,112.40"/>
    </edge>
    <edge id="nout" from="c" to="n" priority="-1">
        <lane id="nout_0" index="0" speed="13.89" length="87.60" shape="104.80,112.40 104.80,200.00"/>
        <lane id="nout_1" index="1" speed="13.89" length="87.60" shape="101.60,112.40 101.60,200.00"/>
    </edge>
    <edge id="sin" from="s" to="c" priority="-1">
        <lane id="sin_0" index="0" speed="13.89" length="87.60" shape="104.80,0.00 104.80,87.60"/>
        <lane id="sin_1" index="1" speed="13.89" length="87.60" shape="101.60,0.00 101.60,87.60"/>
    </edge>
    <edge id="sout" from="c" to="s" priority="-1">
        <lane id="sout_0" index="0" speed="13.89" length="87.60" shape="95.20,87.60 95.20,0.00"/>
        <lane id="sout_1" index="1" speed="13.89" length="87.60" shape="98.40,87.60 98.40,0.00"/>
    </edge>
    <edge id="win" from="w" to="c" priority="-1">
        <lane id="win_0" index="0" speed="13.89" length="87.60" shape="0.00,95.20 87.60,95.20"/>
        <lane id="win_1" index="1" speed="13.89" length="87.60" shape="0.00,98.40 87.60,98.40"/>
    </edge>
    <edge id="wout" from="c" to="w" priority="-1">
        <lane id="wout_0" index="0" speed="13.89" length="87.60" shape="87.60,104.80 0.00,104.80"/>
        <lane id="wout_1" index="1" speed="13.89" length="87.60" shape="87.60,101.60 0.00,101.60"/>
    </edge>

    <junction id="c" type="priority" x="100.00" y="100.00" incLanes="nin_0 nin_1 ein_0 ein_1 sin_0 sin_1 win_0 win_1" intLanes=":c_0_0 :c_1_0 :c_12_0 :c_3_0 :c_4_0 :c_5_0 :c_6_0 :c_7_0 :c_13_0 :c_9_0 :c_10_0 :c_11_0" shape="93.60,112.40 106.40,112.40 107.07,109.07 107.90,107.90 109.07,107.07 110.57,106.57 112.40,106.40 112.40,93.60 109.07,92.93 107.90,92.10 107.07,90.93 106.57,89.43 106.40,87.60 93.60,87.60 92.93,90.93 92.10,92.10 90.93,92.93 89.43,93.43 87.60,93.60 87.60,106.40 90.93,107.07 92.10,107.90 92.93,109.07 93.43,110.57" radius="6.00">
        <request index="0"  response="000000000000" foes="000000010000" cont="0"/>
        <request index="1"  response="000000000000" foes="111100010000" cont="0"/>
        <request index="2"  response="000010000000" foes="100010110000" cont="1"/>
        <request index="3"  response="000010000000" foes="000010000000" cont="0"/>
        <request index="4"  response="000010000111" foes="100010000111" cont="0"/>
        <request index="5"  response="010110000100" foes="010110000100" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000000" cont="0"/>
        <request index="7"  response="000000000000" foes="010000111100" cont="0"/>
        <request index="8"  response="000000000010" foes="110000100010" cont="1"/>
        <request index="9"  response="000000000010" foes="000000000010" cont="0"/>
        <request index="10" response="000111000010" foes="000111100010" cont="0"/>
        <request index="11" response="000100010110" foes="000100010110" cont="0"/>
    </junction>
    <junction id="e" type="dead_end" x="200.00" y="100.00" incLanes="eout_0 eout_1" intLanes="" shape="200.00,100.00 200.00,93.60 200.00,100.00"/>
    <junction id="n" type="dead_end" x="100.00" y="200.00" incLanes="nout_0 nout_1" intLanes="" shape="100.00,200.00 106.40,200.00 100.00,200.00"/>
    <junction id="s" type="dead_end" x="100.00" y="0.00" incLanes="sout_0 sout_1" intLanes="" shape="100.00,0.00 93.60,0.00 100.00,0.00"/>
    <junction id="w" type="dead_end" x="0.00" y="100.00" incLanes="wout_0 wout_1" intLanes="" shape="0.00,100.00 0.00,106.40 0.00,100.00"/>

    <junction id=":c_12_0" type="internal" x="102.04" y="101.82" incLanes=":c_2_0 sin_0" intLanes=":c_4_0 :c_5_0 :c_6_0 :c_7_0 :c_10_0 :c_11_0"/>
    <junction id=":c_13_0" type="internal" x="97.96" y="98.18" incLanes=":c_8_0 nin_0" intLanes=":c_0_0 :c_1_0 :c_4_0 :c_5_0 :c_10_0 :c_11_0"/>

    <connection from="ein" to="nout" fromLane="0" toLane="0" via=":c_3_0" dir="r" state="m"/>
    <connection from="ein" to="wout" fromLane="0" toLane="0" via=":c_4_0" dir="s" state="m"/>
    <connection from="ein" to="sout" fromLane="1" toLane="1" via=":c_5_0" dir="l" state="m"/>
    <connection from="nin" to="wout" fromLane="0" toLane="0" via=":c_0_0" dir="r" state="M"/>
    <connection from="nin" to="sout" fromLane="0" toLane="0" via=":c_1_0" dir="s" state="M"/>
    <connection from="nin" to="eout" fromLane="1" toLane="1" via=":c_2_0" dir="l" state="m"/>
    <connection from="sin" to="eout" fromLane="0" toLane="0" via=":c_6_0" dir="r" state="M"/>
    <connection from="sin" to="nout" fromLane="0" toLane="0" via=":c_7_0" dir="s" state="M"/>
    <connection from="sin" to="wout" fromLane="1" toLane="1" via=":c_8_0" dir="l" state="m"/>
    <connection from="win" to="sout" fromLane="0" toLane="0" via=":c_9_0" dir="r" state="m"/>
    <connection from="win" to="eout" fromLane="0" toLane="0" via=":c_10_0" dir="s" state="m"/>
    <connection from="win" to="nout" fromLane="1" toLane="1" via=":c_11_0" dir="l" state="m"/>

    <connection from=":c_0" to="wout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_1" to="sout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_2" to="eout" fromLane="0" toLane="1" via=":c_12_0" dir="l" state="m"/>
    <connection from=":c_12" to="eout" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":c_3" to="nout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_4" to="wout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_5" to="sout" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":c_6" to="eout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_7" to="nout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_8" to="wout" fromLane="0" toLane="1" via=":c_13_0" dir="l" state="m"/>
    <connection from=":c_13" to="wout" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":c_9" to="sout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_10" to="eout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_11" to="nout" fromLane="0" toLane="1" dir="l" state="M"/>

</net>
