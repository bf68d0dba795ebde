<?xml version="1.0" encoding="UTF-8"?>


<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="94.00,98.50" convBoundary="0.00,0.00,194.00,185.10" origBoundary="-94.00,-98.50,100.00,86.60" projParameter="!"/>

    <edge id=":c_0" function="internal">
        <lane id=":c_0_0" index="0" speed="7.24" length="13.72" shape="98.39,109.30 95.92,106.11 93.26,104.73 90.40,105.17 87.34,107.43"/>
    </edge>
    <edge id=":c_1" function="internal">
        <lane id=":c_1_0" index="0" speed="13.89" length="20.33" shape="98.39,109.30 95.60,105.67 91.56,101.78 87.11,98.39 83.09,96.23"/>
    </edge>
    <edge id=":c_2" function="internal">
        <lane id=":c_2_0" index="0" speed="13.89" length="21.39" shape="98.39,109.30 96.54,104.92 95.00,99.15 94.08,93.27 94.13,88.56"/>
    </edge>
    <edge id=":c_3" function="internal">
        <lane id=":c_3_0" index="0" speed="7.94" length="19.53" shape="98.39,109.30 96.15,103.87 96.60,100.00 99.73,97.67 105.54,96.90"/>
    </edge>
    <edge id=":c_4" function="internal">
        <lane id=":c_4_0" index="0" speed="6.35" length="11.97" shape="105.54,100.10 101.98,100.57 100.06,102.00 99.79,104.37 101.16,107.70"/>
    </edge>
    <edge id=":c_5" function="internal">
        <lane id=":c_5_0" index="0" speed="13.89" length="20.14" shape="105.54,100.10 100.32,100.56 95.55,101.93 91.22,104.22 87.34,107.43"/>
    </edge>
    <edge id=":c_6" function="internal">
        <lane id=":c_6_0" index="0" speed="13.89" length="22.83" shape="105.54,100.10 100.59,99.74 94.21,98.81 87.88,97.56 83.09,96.23"/>
    </edge>
    <edge id=":c_7" function="internal">
        <lane id=":c_7_0" index="0" speed="8.72" length="6.77" shape="105.54,100.10 99.79,99.38 98.94,98.90"/>
    </edge>
    <edge id=":c_20" function="internal">
        <lane id=":c_20_0" index="0" speed="8.72" length="12.54" shape="98.94,98.90 95.96,97.21 94.08,93.61 94.13,88.56"/>
    </edge>
    <edge id=":c_8" function="internal">
        <lane id=":c_8_0" index="0" speed="7.37" length="13.48" shape="97.28,89.11 97.28,92.52 98.66,94.95 101.41,96.41 105.54,96.90"/>
    </edge>
    <edge id=":c_9" function="internal">
        <lane id=":c_9_0" index="0" speed="13.89" length="19.22" shape="97.28,89.11 97.17,93.49 97.96,98.63 99.37,103.66 101.16,107.70"/>
    </edge>
    <edge id=":c_10" function="internal">
        <lane id=":c_10_0" index="0" speed="13.89" length="21.01" shape="97.28,89.11 95.86,93.55 93.31,98.79 90.26,103.77 87.34,107.43"/>
    </edge>
    <edge id=":c_11" function="internal">
        <lane id=":c_11_0" index="0" speed="8.63" length="18.91" shape="97.28,89.11 95.63,93.89 92.72,96.66 88.54,97.45 83.09,96.23"/>
    </edge>
    <edge id=":c_12" function="internal">
        <lane id=":c_12_0" index="0" speed="7.27" length="13.07" shape="84.19,93.23 88.02,94.10 90.96,93.62 92.99,91.77 94.13,88.56"/>
    </edge>
    <edge id=":c_13" function="internal">
        <lane id=":c_13_0" index="0" speed="13.89" length="21.72" shape="84.19,93.23 88.80,94.52 94.75,95.70 100.76,96.57 105.54,96.90"/>
    </edge>
    <edge id=":c_14" function="internal">
        <lane id=":c_14_0" index="0" speed="13.89" length="3.06" shape="84.19,93.23 86.86,94.71"/>
    </edge>
    <edge id=":c_15" function="internal">
        <lane id=":c_15_0" index="0" speed="8.03" length="3.32" shape="84.19,93.23 87.12,94.78"/>
    </edge>
    <edge id=":c_21" function="internal">
        <lane id=":c_21_0" index="0" speed="13.89" length="19.45" shape="86.86,94.71 88.47,95.60 93.50,99.48 98.11,103.85 101.16,107.70"/>
    </edge>
    <edge id=":c_22" function="internal">
        <lane id=":c_22_0" index="0" speed="8.03" length="15.73" shape="87.12,94.78 89.15,95.85 91.33,99.09 90.73,102.95 87.34,107.43"/>
    </edge>
    <edge id=":c_16" function="internal">
        <lane id=":c_16_0" index="0" speed="6.49" length="11.98" shape="85.07,105.16 87.21,102.35 87.59,99.92 86.22,97.88 83.09,96.23"/>
    </edge>
    <edge id=":c_17" function="internal">
        <lane id=":c_17_0" index="0" speed="13.89" length="19.10" shape="85.07,105.16 87.86,101.77 90.60,97.38 92.85,92.73 94.13,88.56"/>
    </edge>
    <edge id=":c_18" function="internal">
        <lane id=":c_18_0" index="0" speed="13.89" length="22.34" shape="85.07,105.16 89.06,102.38 94.76,99.71 100.73,97.69 105.54,96.90"/>
    </edge>
    <edge id=":c_19" function="internal">
        <lane id=":c_19_0" index="0" speed="8.62" length="19.94" shape="85.07,105.16 89.55,101.85 93.73,101.16 97.60,103.11 101.16,107.70"/>
    </edge>

    <edge id="ain" from="a" to="c" priority="-1">
        <lane id="ain_0" index="0" speed="13.89" length="88.46" shape="194.00,100.10 105.54,100.10"/>
    </edge>
    <edge id="aout" from="c" to="a" priority="-1">
        <lane id="aout_0" index="0" speed="13.89" length="88.46" shape="105.54,96.90 194.00,96.90"/>
    </edge>
    <edge id="bin" from="b" to="c" priority="-1">
        <lane id="bin_0" index="0" speed="13.89" length="88.46" shape="142.61,185.90 98.39,109.30"/>
    </edge>
    <edge id="bout" from="c" to="b" priority="-1">
        <lane id="bout_0" index="0" speed="13.89" length="88.46" shape="101.16,107.70 145.39,184.30"/>
    </edge>
    <edge id="din" from="d" to="c" priority="-1">
        <lane id="din_0" index="0" speed="13.89" length="88.96" shape="22.17,168.07 85.07,105.16"/>
    </edge>
    <edge id="dout" from="c" to="d" priority="-1">
        <lane id="dout_0" index="0" speed="13.89" length="88.96" shape="87.34,107.43 24.43,170.33"/>
    </edge>
    <edge id="fin" from="f" to="c" priority="-1">
        <lane id="fin_0" index="0" speed="13.89" length="89.00" shape="0.55,62.80 84.19,93.23"/>
    </edge>
    <edge id="fout" from="c" to="f" priority="-1">
        <lane id="fout_0" index="0" speed="13.89" length="89.00" shape="83.09,96.23 -0.55,65.80"/>
    </edge>
    <edge id="gin" from="g" to="c" priority="-1">
        <lane id="gin_0" index="0" speed="13.89" length="90.21" shape="112.98,0.28 97.28,89.11"/>
    </edge>
    <edge id="gout" from="c" to="g" priority="-1">
        <lane id="gout_0" index="0" speed="13.89" length="90.21" shape="94.13,88.56 109.82,-0.28"/>
    </edge>

    <junction id="a" type="dead_end" x="194.00" y="98.50" incLanes="aout_0" intLanes="" shape="194.00,98.50 194.00,95.30 194.00,98.50"/>
    <junction id="b" type="dead_end" x="144.00" y="185.10" incLanes="bout_0" intLanes="" shape="144.00,185.10 146.77,183.50 144.00,185.10"/>
    <junction id="c" type="priority" x="94.00" y="98.50" incLanes="bin_0 ain_0 gin_0 fin_0 din_0" intLanes=":c_0_0 :c_1_0 :c_2_0 :c_3_0 :c_4_0 :c_5_0 :c_6_0 :c_20_0 :c_8_0 :c_9_0 :c_10_0 :c_11_0 :c_12_0 :c_13_0 :c_21_0 :c_22_0 :c_16_0 :c_17_0 :c_18_0 :c_19_0" shape="97.00,110.10 102.54,106.90 101.54,104.01 101.79,103.00 102.54,102.28 103.79,101.84 105.54,101.70 105.54,95.30 103.21,95.14 101.37,94.64 100.01,93.82 99.14,92.67 98.75,91.20 98.86,89.39 92.56,88.28 91.22,91.29 90.08,92.10 88.62,92.44 86.83,92.31 84.73,91.72 82.55,97.74 85.21,99.35 85.71,100.34 85.67,101.45 85.08,102.68 83.94,104.03 88.47,108.56 90.05,107.25 91.57,106.57 93.02,106.52 94.41,107.09 95.74,108.28" radius="6.00">
        <request index="0"  response="00001000010000100000" foes="00001000010000100000" cont="0"/>
        <request index="1"  response="11111000010001100000" foes="11111000110001100000" cont="0"/>
        <request index="2"  response="00100111000011100000" foes="11100111110011100000" cont="0"/>
        <request index="3"  response="11000110001111100000" foes="11000110001111100000" cont="0"/>
        <request index="4"  response="00000000000000000000" foes="10000100001000000000" cont="0"/>
        <request index="5"  response="00000000000000000000" foes="10001100011000001111" cont="0"/>
        <request index="6"  response="00000000000000000000" foes="01111100111000001110" cont="0"/>
        <request index="7"  response="00000011000000000000" foes="01100011111000001100" cont="1"/>
        <request index="8"  response="00000010000000000000" foes="01000010000000001000" cont="0"/>
        <request index="9"  response="00000110000011110000" foes="11000110000011111000" cont="0"/>
        <request index="10" response="00001110000011100100" foes="11001110000011100111" cont="0"/>
        <request index="11" response="00111110000011000110" foes="00111110000011000110" cont="0"/>
        <request index="12" response="00000000000000000000" foes="00100000000010000100" cont="0"/>
        <request index="13" response="00000000000000000000" foes="01100000111110001100" cont="0"/>
        <request index="14" response="00000000000001110000" foes="11100000111001111100" cont="1"/>
        <request index="15" response="00000000000001100000" foes="11100000110001100011" cont="1"/>
        <request index="16" response="00000000000001000000" foes="00000000100001000010" cont="0"/>
        <request index="17" response="00001111000011000000" foes="00001111100011000110" cont="0"/>
        <request index="18" response="00001110011111000100" foes="00001110011111001110" cont="0"/>
        <request index="19" response="00001100011000110100" foes="00001100011000111110" cont="0"/>
    </junction>
    <junction id="d" type="dead_end" x="23.30" y="169.20" incLanes="dout_0" intLanes="" shape="23.30,169.20 25.56,171.46 23.30,169.20"/>
    <junction id="f" type="dead_end" x="0.00" y="64.30" incLanes="fout_0" intLanes="" shape="0.00,64.30 -1.09,67.31 0.00,64.30"/>
    <junction id="g" type="dead_end" x="111.40" y="0.00" incLanes="gout_0" intLanes="" shape="111.40,0.00 108.25,-0.56 111.40,0.00"/>

    <junction id=":c_20_0" type="internal" x="98.94" y="98.90" incLanes=":c_7_0 fin_0" intLanes=":c_2_0 :c_3_0 :c_9_0 :c_10_0 :c_11_0 :c_12_0 :c_13_0 :c_17_0 :c_18_0"/>
    <junction id=":c_21_0" type="internal" x="86.86" y="94.71" incLanes=":c_14_0 ain_0" intLanes=":c_2_0 :c_3_0 :c_4_0 :c_5_0 :c_6_0 :c_9_0 :c_10_0 :c_11_0 :c_17_0 :c_18_0 :c_19_0"/>
    <junction id=":c_22_0" type="internal" x="87.12" y="94.78" incLanes=":c_15_0 ain_0" intLanes=":c_0_0 :c_1_0 :c_5_0 :c_6_0 :c_10_0 :c_11_0 :c_17_0 :c_18_0 :c_19_0"/>

    <connection from="ain" to="bout" fromLane="0" toLane="0" via=":c_4_0" dir="r" state="M"/>
    <connection from="ain" to="dout" fromLane="0" toLane="0" via=":c_5_0" dir="R" state="M"/>
    <connection from="ain" to="fout" fromLane="0" toLane="0" via=":c_6_0" dir="s" state="M"/>
    <connection from="ain" to="gout" fromLane="0" toLane="0" via=":c_7_0" dir="l" state="m"/>
    <connection from="bin" to="dout" fromLane="0" toLane="0" via=":c_0_0" dir="r" state="m"/>
    <connection from="bin" to="fout" fromLane="0" toLane="0" via=":c_1_0" dir="R" state="m"/>
    <connection from="bin" to="gout" fromLane="0" toLane="0" via=":c_2_0" dir="s" state="m"/>
    <connection from="bin" to="aout" fromLane="0" toLane="0" via=":c_3_0" dir="l" state="m"/>
    <connection from="din" to="fout" fromLane="0" toLane="0" via=":c_16_0" dir="r" state="m"/>
    <connection from="din" to="gout" fromLane="0" toLane="0" via=":c_17_0" dir="s" state="m"/>
    <connection from="din" to="aout" fromLane="0" toLane="0" via=":c_18_0" dir="L" state="m"/>
    <connection from="din" to="bout" fromLane="0" toLane="0" via=":c_19_0" dir="l" state="m"/>
    <connection from="fin" to="gout" fromLane="0" toLane="0" via=":c_12_0" dir="r" state="M"/>
    <connection from="fin" to="aout" fromLane="0" toLane="0" via=":c_13_0" dir="s" state="M"/>
    <connection from="fin" to="bout" fromLane="0" toLane="0" via=":c_14_0" dir="L" state="m"/>
    <connection from="fin" to="dout" fromLane="0" toLane="0" via=":c_15_0" dir="l" state="m"/>
    <connection from="gin" to="aout" fromLane="0" toLane="0" via=":c_8_0" dir="r" state="m"/>
    <connection from="gin" to="bout" fromLane="0" toLane="0" via=":c_9_0" dir="R" state="m"/>
    <connection from="gin" to="dout" fromLane="0" toLane="0" via=":c_10_0" dir="s" state="m"/>
    <connection from="gin" to="fout" fromLane="0" toLane="0" via=":c_11_0" dir="l" state="m"/>

    <connection from=":c_0" to="dout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_1" to="fout" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":c_2" to="gout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_3" to="aout" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":c_4" to="bout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_5" to="dout" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":c_6" to="fout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_7" to="gout" fromLane="0" toLane="0" via=":c_20_0" dir="l" state="m"/>
    <connection from=":c_20" to="gout" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":c_8" to="aout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_9" to="bout" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":c_10" to="dout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_11" to="fout" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":c_12" to="gout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_13" to="aout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_14" to="bout" fromLane="0" toLane="0" via=":c_21_0" dir="L" state="m"/>
    <connection from=":c_21" to="bout" fromLane="0" toLane="0" dir="L" state="M"/>
    <connection from=":c_15" to="dout" fromLane="0" toLane="0" via=":c_22_0" dir="l" state="m"/>
    <connection from=":c_22" to="dout" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":c_16" to="fout" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":c_17" to="gout" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_18" to="aout" fromLane="0" toLane="0" dir="L" state="M"/>
    <connection from=":c_19" to="bout" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
