<?xml version="1.0"?>
<graph><node><id>a</id></node></graph>
