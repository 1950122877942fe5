<?xml version="1.0" encoding="UTF-8" ?>
<document>
<node><id>a</id><type>CURVE</type><controls><c>2</c></controls><point>0 0 0</point><point>0 0 1e300</point></node>
<node><id>b</id><type>CURVE</type><controls><c>2</c></controls><point>1 0 0</point><point>1 0 1</point></node>
<edge><id>a : b</id><type>POINT</type><n>a</n><n>b</n><coord><uv>0 0 0 0</uv></coord><coord><uv>0 0 0 0</uv></coord></edge>
</document>
