<?xml version="1.0" encoding="UTF-8"?>
<!-- indoorload code list for navi:function (codeSpace urn:x-indoorload:codes:function); written by hand, validated against GML 3.2.1 dictionary.xsd. -->
<gml:Dictionary xmlns:gml="http://www.opengis.net/gml/3.2" gml:id="indoorload_function">
  <gml:description>Values of navi:function in IndoorGML documents written by indoorload (README, "IndoorGML document").</gml:description>
  <gml:identifier codeSpace="urn:x-indoorload:codes">function</gml:identifier>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="function_general">
      <gml:description>A space people stay in: rooms and halls.</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:function">general</gml:identifier>
      <gml:name>general</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="function_horizontal_transition">
      <gml:description>A space for moving between spaces of one storey: corridors.</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:function">horizontal transition</gml:identifier>
      <gml:name>horizontal transition</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="function_vertical_transition">
      <gml:description>A space for moving between storeys or floor levels: stairs, slopes, landings, vestibules.</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:function">vertical transition</gml:identifier>
      <gml:name>vertical transition</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="function_connection">
      <gml:description>An opening between two spaces: doors.</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:function">connection</gml:identifier>
      <gml:name>connection</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="function_anchor">
      <gml:description>An opening between the building and the outside: entrances.</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:function">anchor</gml:identifier>
      <gml:name>anchor</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
</gml:Dictionary>
