<!-- A four-arm cross with two lanes each way: a left-turn lane and a through-and-right lane in. -->
<nodes>
  <node id="c" x="0" y="0" type="priority"/>
  <node id="s" x="0" y="-100"/>
  <node id="e" x="100" y="0"/>
  <node id="n" x="0" y="100"/>
  <node id="w" x="-100" y="0"/>
</nodes>
