<edges>
  <edge id="ein" from="e" to="c" numLanes="1"/>
  <edge id="eout" from="c" to="e" numLanes="1"/>
  <edge id="win" from="w" to="c" numLanes="1"/>
  <edge id="wout" from="c" to="w" numLanes="1"/>
  <edge id="sin" from="s" to="c" numLanes="1"/>
  <edge id="sout" from="c" to="s" numLanes="1"/>
</edges>
