<?xml version="1.0" encoding="UTF-8" ?>
<document>
<node><id>a</id><type>CURVE</type><mesh>meshes/bad_face.obj</mesh><controls><c>2</c></controls><point>0 0 0</point><point>0 0 1</point></node>
</document>
