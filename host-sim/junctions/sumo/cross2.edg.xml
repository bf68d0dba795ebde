<edges>
  <edge id="sin" from="s" to="c" numLanes="2"/>
  <edge id="sout" from="c" to="s" numLanes="2"/>
  <edge id="ein" from="e" to="c" numLanes="2"/>
  <edge id="eout" from="c" to="e" numLanes="2"/>
  <edge id="nin" from="n" to="c" numLanes="2"/>
  <edge id="nout" from="c" to="n" numLanes="2"/>
  <edge id="win" from="w" to="c" numLanes="2"/>
  <edge id="wout" from="c" to="w" numLanes="2"/>
</edges>
