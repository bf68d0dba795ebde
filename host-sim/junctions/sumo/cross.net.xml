<?xml version="1.0" encoding="UTF-8"?>


<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="200.00,200.00" convBoundary="0.00,0.00,400.00,400.00" origBoundary="-200.00,-200.00,200.00,200.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="7.57" length="12.50" width="3.50" shape="198.25,209.50 197.77,206.11 196.31,203.69 193.89,202.23 190.50,201.75"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="19.00" width="3.50" shape="198.25,209.50 198.25,190.50"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="9.00" length="5.14" width="3.50" shape="198.25,209.50 198.95,204.58 199.04,204.43"/>
    </edge>
    <edge id=":C_12" function="internal">
        <lane id=":C_12_0" index="0" speed="9.00" length="13.00" width="3.50" shape="199.04,204.43 201.06,201.06 204.58,198.95 209.50,198.25"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="7.57" length="12.50" width="3.50" shape="209.50,201.75 206.11,202.23 203.69,203.69 202.23,206.11 201.75,209.50"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="19.00" width="3.50" shape="209.50,201.75 190.50,201.75"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="9.00" length="18.14" width="3.50" shape="209.50,201.75 204.58,201.05 201.06,198.94 198.95,195.42 198.25,190.50"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="7.57" length="12.50" width="3.50" shape="201.75,190.50 202.23,193.89 203.69,196.31 206.11,197.77 209.50,198.25"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="13.89" length="19.00" width="3.50" shape="201.75,190.50 201.75,209.50"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="9.00" length="5.14" width="3.50" shape="201.75,190.50 201.05,195.42 200.96,195.57"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="9.00" length="13.00" width="3.50" shape="200.96,195.57 198.94,198.94 195.42,201.05 190.50,201.75"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="7.57" length="12.50" width="3.50" shape="190.50,198.25 193.89,197.77 196.31,196.31 197.77,193.89 198.25,190.50"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="13.89" length="19.00" width="3.50" shape="190.50,198.25 209.50,198.25"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="9.00" length="18.14" width="3.50" shape="190.50,198.25 195.42,198.95 198.94,201.06 201.05,204.58 201.75,209.50"/>
    </edge>

    <edge id="in1" from="N1" to="C" priority="-1">
        <lane id="in1_0" index="0" speed="13.89" length="190.50" width="3.50" shape="201.75,0.00 201.75,190.50"/>
    </edge>
    <edge id="in2" from="N2" to="C" priority="-1">
        <lane id="in2_0" index="0" speed="13.89" length="190.50" width="3.50" shape="400.00,201.75 209.50,201.75"/>
    </edge>
    <edge id="in3" from="N3" to="C" priority="-1">
        <lane id="in3_0" index="0" speed="13.89" length="190.50" width="3.50" shape="198.25,400.00 198.25,209.50"/>
    </edge>
    <edge id="in4" from="N4" to="C" priority="-1">
        <lane id="in4_0" index="0" speed="13.89" length="190.50" width="3.50" shape="0.00,198.25 190.50,198.25"/>
    </edge>
    <edge id="out1" from="C" to="N1" priority="-1">
        <lane id="out1_0" index="0" speed="13.89" length="190.50" width="3.50" shape="198.25,190.50 198.25,0.00"/>
    </edge>
    <edge id="out2" from="C" to="N2" priority="-1">
        <lane id="out2_0" index="0" speed="13.89" length="190.50" width="3.50" shape="209.50,198.25 400.00,198.25"/>
    </edge>
    <edge id="out3" from="C" to="N3" priority="-1">
        <lane id="out3_0" index="0" speed="13.89" length="190.50" width="3.50" shape="201.75,209.50 201.75,400.00"/>
    </edge>
    <edge id="out4" from="C" to="N4" priority="-1">
        <lane id="out4_0" index="0" speed="13.89" length="190.50" width="3.50" shape="190.50,201.75 0.00,201.75"/>
    </edge>

    <junction id="C" type="priority" x="200.00" y="200.00" incLanes="in3_0 in2_0 in1_0 in4_0" intLanes=":C_0_0 :C_1_0 :C_12_0 :C_3_0 :C_4_0 :C_5_0 :C_6_0 :C_7_0 :C_13_0 :C_9_0 :C_10_0 :C_11_0" shape="196.50,209.50 203.50,209.50 204.17,206.17 205.00,205.00 206.17,204.17 207.67,203.67 209.50,203.50 209.50,196.50 206.17,195.83 205.00,195.00 204.17,193.83 203.67,192.33 203.50,190.50 196.50,190.50 195.83,193.83 195.00,195.00 193.83,195.83 192.33,196.33 190.50,196.50 190.50,203.50 193.83,204.17 195.00,205.00 195.83,206.17 196.33,207.67" radius="6.00">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="000000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="000011000000" foes="110011110000" cont="1"/>
        <request index="3"  response="000010000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000110000111" foes="100110000111" cont="0"/>
        <request index="5"  response="011110000110" foes="011110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000000000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000000011" foes="110000110011" cont="1"/>
        <request index="9"  response="000000000010" foes="000000100010" cont="0"/>
        <request index="10" response="000111000110" foes="000111100110" cont="0"/>
        <request index="11" response="000110011110" foes="000110011110" cont="0"/>
    </junction>
    <junction id="N1" type="dead_end" x="200.00" y="0.00" incLanes="out1_0" intLanes="" shape="200.00,0.00 196.50,0.00 200.00,0.00"/>
    <junction id="N2" type="dead_end" x="400.00" y="200.00" incLanes="out2_0" intLanes="" shape="400.00,200.00 400.00,196.50 400.00,200.00"/>
    <junction id="N3" type="dead_end" x="200.00" y="400.00" incLanes="out3_0" intLanes="" shape="200.00,400.00 203.50,400.00 200.00,400.00"/>
    <junction id="N4" type="dead_end" x="0.00" y="200.00" incLanes="out4_0" intLanes="" shape="0.00,200.00 0.00,203.50 0.00,200.00"/>

    <junction id=":C_12_0" type="internal" x="199.04" y="204.43" incLanes=":C_2_0 in1_0" intLanes=":C_4_0 :C_5_0 :C_6_0 :C_7_0 :C_10_0 :C_11_0"/>
    <junction id=":C_13_0" type="internal" x="200.96" y="195.57" incLanes=":C_8_0 in3_0" intLanes=":C_0_0 :C_1_0 :C_4_0 :C_5_0 :C_10_0 :C_11_0"/>

    <connection from="in1" to="out2" fromLane="0" toLane="0" via=":C_6_0" dir="r" state="M"/>
    <connection from="in1" to="out3" fromLane="0" toLane="0" via=":C_7_0" dir="s" state="M"/>
    <connection from="in1" to="out4" fromLane="0" toLane="0" via=":C_8_0" dir="l" state="m"/>
    <connection from="in2" to="out3" fromLane="0" toLane="0" via=":C_3_0" dir="r" state="m"/>
    <connection from="in2" to="out4" fromLane="0" toLane="0" via=":C_4_0" dir="s" state="m"/>
    <connection from="in2" to="out1" fromLane="0" toLane="0" via=":C_5_0" dir="l" state="m"/>
    <connection from="in3" to="out4" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="M"/>
    <connection from="in3" to="out1" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="M"/>
    <connection from="in3" to="out2" fromLane="0" toLane="0" via=":C_2_0" dir="l" state="m"/>
    <connection from="in4" to="out1" fromLane="0" toLane="0" via=":C_9_0" dir="r" state="m"/>
    <connection from="in4" to="out2" fromLane="0" toLane="0" via=":C_10_0" dir="s" state="m"/>
    <connection from="in4" to="out3" fromLane="0" toLane="0" via=":C_11_0" dir="l" state="m"/>

    <connection from=":C_0" to="out4" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="out1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="out2" fromLane="0" toLane="0" via=":C_12_0" dir="l" state="m"/>
    <connection from=":C_12" to="out2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_3" to="out3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="out4" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_5" to="out1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_6" to="out2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_7" to="out3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_8" to="out4" fromLane="0" toLane="0" via=":C_13_0" dir="l" state="m"/>
    <connection from=":C_13" to="out4" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_9" to="out1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_10" to="out2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="out3" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
