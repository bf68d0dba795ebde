<!-- A T-junction, one lane each way: the stem from the south. -->
<nodes>
  <node id="c" x="0" y="0" type="priority"/>
  <node id="e" x="100" y="0"/>
  <node id="w" x="-100" y="0"/>
  <node id="s" x="0" y="-100"/>
</nodes>
