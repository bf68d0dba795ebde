<connections>
  <connection from="sin" to="eout" fromLane="0" toLane="0"/>
  <connection from="sin" to="nout" fromLane="0" toLane="0"/>
  <connection from="sin" to="wout" fromLane="1" toLane="1"/>
  <connection from="ein" to="nout" fromLane="0" toLane="0"/>
  <connection from="ein" to="wout" fromLane="0" toLane="0"/>
  <connection from="ein" to="sout" fromLane="1" toLane="1"/>
  <connection from="nin" to="wout" fromLane="0" toLane="0"/>
  <connection from="nin" to="sout" fromLane="0" toLane="0"/>
  <connection from="nin" to="eout" fromLane="1" toLane="1"/>
  <connection from="win" to="sout" fromLane="0" toLane="0"/>
  <connection from="win" to="eout" fromLane="0" toLane="0"/>
  <connection from="win" to="nout" fromLane="1" toLane="1"/>
</connections>
