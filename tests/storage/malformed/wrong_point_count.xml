<?xml version="1.0" encoding="UTF-8" ?>
<document>
<node>
	<id>a</id>
	<type>CURVE</type>
<controls><c>3</c></controls>
<point>0 0 0</point><point>0 0 1</point></node>
</document>
