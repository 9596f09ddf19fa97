<?xml version="1.0" encoding="UTF-8"?>
<!-- indoorload code list for navi:usage (codeSpace urn:x-indoorload:codes:usage); written by hand, validated against GML 3.2.1 dictionary.xsd. -->
<gml:Dictionary xmlns:gml="http://www.opengis.net/gml/3.2" gml:id="indoorload_usage">
  <gml:description>Values of navi:usage in IndoorGML documents written by indoorload (README, "IndoorGML document").</gml:description>
  <gml:identifier codeSpace="urn:x-indoorload:codes">usage</gml:identifier>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="usage_unknown">
      <gml:description>The scan does not tell what the space is used for.</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:usage">unknown</gml:identifier>
      <gml:name>unknown</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="usage_passage">
      <gml:description>The cell is walked through.</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:usage">passage</gml:identifier>
      <gml:name>passage</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
</gml:Dictionary>
