<?xml version="1.0" encoding="UTF-8" ?>
<document>
<node><id>a</id><type>CURVE</type><controls><c>2</c></controls><point>0 0 0</point><point>0 0 1</point></node>
<node><id>b</id><type>CURVE</type><controls><c>2</c></controls><point>1 0 0</point><point>1 0 1</point></node>
</document>
