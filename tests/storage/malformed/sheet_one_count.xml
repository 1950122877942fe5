<?xml version="1.0" encoding="UTF-8" ?>
<document>
<node>
	<id>s</id>
	<type>SHEET</type>
<controls><c>4</c></controls>
<point>0 0 0</point><point>0 0 1</point><point>0 1 0</point><point>0 1 1</point></node>
</document>
