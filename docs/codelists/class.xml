<?xml version="1.0" encoding="UTF-8"?>
<!-- indoorload code list for navi:class (codeSpace urn:x-indoorload:codes:class); written by hand, validated against GML 3.2.1 dictionary.xsd. -->
<gml:Dictionary xmlns:gml="http://www.opengis.net/gml/3.2" gml:id="indoorload_class">
  <gml:description>Values of navi:class in IndoorGML documents written by indoorload (README, "IndoorGML document").</gml:description>
  <gml:identifier codeSpace="urn:x-indoorload:codes">class</gml:identifier>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="class_room">
      <gml:description>A room: a floor space that is not a corridor, hall, landing or vestibule (navi:GeneralSpace).</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:class">room</gml:identifier>
      <gml:name>room</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="class_hall">
      <gml:description>A large open room, larger than spaces.hall_min_area, subspaced like a corridor (navi:GeneralSpace).</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:class">hall</gml:identifier>
      <gml:name>hall</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="class_corridor">
      <gml:description>A long, narrow floor space joining two or more spaces through doors (navi:TransitionSpace).</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:class">corridor</gml:identifier>
      <gml:name>corridor</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="class_stair">
      <gml:description>A staircase: a cell most of whose walkable voxels are stair voxels, from its lowest to its highest step (navi:TransitionSpace).</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:class">stair</gml:identifier>
      <gml:name>stair</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="class_slope">
      <gml:description>A ramp: a cell most of whose walkable voxels are slope voxels (navi:TransitionSpace).</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:class">slope</gml:identifier>
      <gml:name>slope</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="class_landing">
      <gml:description>A room that two or more stair or slope ends lead to and no door: the landing between two flights (navi:TransitionSpace).</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:class">landing</gml:identifier>
      <gml:name>landing</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="class_vestibule">
      <gml:description>A room of at most spaces.vestibule_max_area that a stair end and a door lead to: a stair's vestibule (navi:TransitionSpace).</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:class">vestibule</gml:identifier>
      <gml:name>vestibule</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="class_door">
      <gml:description>A doorway between two spaces, the cell of the opening in the wall (navi:ConnectionSpace).</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:class">door</gml:identifier>
      <gml:name>door</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
  <gml:dictionaryEntry>
    <gml:Definition gml:id="class_entrance">
      <gml:description>A doorway with a space on one side only, where the building is entered (navi:AnchorSpace).</gml:description>
      <gml:identifier codeSpace="urn:x-indoorload:codes:class">entrance</gml:identifier>
      <gml:name>entrance</gml:name>
    </gml:Definition>
  </gml:dictionaryEntry>
</gml:Dictionary>
