-- Default QGIS styles for the per-dataset layers (sql/30_layers.sql).
--
-- QGIS keeps database styles in `public.layer_styles` and applies the row with
-- useasdefault = true when a layer is opened (FINDINGS, "QGIS 3.22"). The table is
-- created here exactly as QGIS itself creates it, so QGIS can also save further
-- styles into it. The QML documents are written by hand: a minimal QGIS 3
-- document holding one `renderer-v2` with its symbols. Symbol layer properties are
-- given both as `<Option type="Map">` (QGIS ≥ 3.10) and as `<prop k v>` (older
-- readers), as QGIS 3.22 itself writes them.
--
-- Colours follow the thesis's figure conventions: each room its own colour,
-- doors red, stairs orange, subspace nodes white, edges coloured by graph, and
-- edges a wheelchair cannot use (stairs, narrow doors: contract "Tables") dashed.

-- The QGIS style table (same columns and defaults as QGIS's own CREATE TABLE).
CREATE TABLE IF NOT EXISTS public.layer_styles (
    id                serial PRIMARY KEY,
    f_table_catalog   varchar,
    f_table_schema    varchar,
    f_table_name      varchar,
    f_geometry_column varchar,
    stylename         text,
    styleqml          xml,
    stylesld          xml,
    useasdefault      boolean,
    description       text,
    owner             varchar(63) DEFAULT CURRENT_USER,
    ui                xml,
    update_time       timestamp DEFAULT CURRENT_TIMESTAMP,
    type              varchar
);

-- Older QGIS-made tables lack `type`; QGIS matches on it when it is there.
ALTER TABLE public.layer_styles ADD COLUMN IF NOT EXISTS type varchar;

-- XML-escape a value for an attribute.
CREATE OR REPLACE FUNCTION indoor._il_xml_attr(v text)
RETURNS text
LANGUAGE sql IMMUTABLE STRICT
AS $$
  SELECT replace(replace(replace(replace(replace(v, '&', '&amp;'), '<', '&lt;'), '>', '&gt;'), '"', '&quot;'), '''', '&apos;')
$$;

-- The properties of a symbol layer, in both QGIS encodings (Option map and prop list).
CREATE OR REPLACE FUNCTION indoor._il_qml_props(props jsonb)
RETURNS text
LANGUAGE sql IMMUTABLE STRICT
AS $$
  SELECT '<Option type="Map">'
      || string_agg(format('<Option name="%s" type="QString" value="%s"/>', indoor._il_xml_attr(key), indoor._il_xml_attr(value)), '' ORDER BY key)
      || '</Option>'
      || string_agg(format('<prop k="%s" v="%s"/>', indoor._il_xml_attr(key), indoor._il_xml_attr(value)), '' ORDER BY key)
  FROM jsonb_each_text(props)
$$;

-- One symbol: `marker` (SimpleMarker), `line` (SimpleLine) or `fill` (SimpleFill)
-- named `name` (the renderer refers to symbols by name), colour "r,g,b,a".
-- `dashed` applies to lines only.
CREATE OR REPLACE FUNCTION indoor._il_qml_symbol(name text, symbol_type text, color text,
                                                 size double precision DEFAULT NULL, dashed boolean DEFAULT false)
RETURNS text
LANGUAGE sql IMMUTABLE
AS $$
  SELECT format('<symbol name="%s" type="%s" alpha="1" clip_to_extent="1" force_rhr="0"><layer class="%s" enabled="1" locked="0" pass="0">%s</layer></symbol>',
    indoor._il_xml_attr(name), symbol_type,
    CASE symbol_type WHEN 'marker' THEN 'SimpleMarker' WHEN 'line' THEN 'SimpleLine' ELSE 'SimpleFill' END,
    indoor._il_qml_props(CASE symbol_type
      WHEN 'marker' THEN jsonb_build_object(
        'name', 'circle', 'color', color, 'outline_color', '35,35,35,255', 'outline_style', 'solid',
        'outline_width', '0.2', 'outline_width_unit', 'MM', 'size', coalesce(size, 2.6)::text, 'size_unit', 'MM',
        'angle', '0', 'joinstyle', 'bevel', 'scale_method', 'diameter')
      WHEN 'line' THEN jsonb_build_object(
        'line_color', color, 'line_width', coalesce(size, 0.6)::text, 'line_width_unit', 'MM',
        'line_style', CASE WHEN dashed THEN 'dash' ELSE 'solid' END,
        'capstyle', 'round', 'joinstyle', 'round', 'offset', '0', 'offset_unit', 'MM')
      ELSE jsonb_build_object(
        'color', color, 'style', 'solid', 'outline_color', '60,60,60,255', 'outline_style', 'solid',
        'outline_width', coalesce(size, 0.26)::text, 'outline_width_unit', 'MM', 'joinstyle', 'bevel')
    END))
$$;

-- A whole QML document around one renderer-v2 element.
CREATE OR REPLACE FUNCTION indoor._il_qml_document(renderer text)
RETURNS text
LANGUAGE sql IMMUTABLE STRICT
AS $$
  SELECT '<qgis version="3.22.0" styleCategories="Symbology">' || renderer
      || '<blendMode>0</blendMode><featureBlendMode>0</featureBlendMode><layerOpacity>1</layerOpacity></qgis>'
$$;

-- Single-symbol renderer.
CREATE OR REPLACE FUNCTION indoor._il_qml_single(symbol text)
RETURNS text
LANGUAGE sql IMMUTABLE STRICT
AS $$
  SELECT indoor._il_qml_document(
    '<renderer-v2 type="singleSymbol" symbollevels="0" enableorderby="0" forceraster="0"><symbols>'
    || symbol || '</symbols><rotation/><sizescale/></renderer-v2>')
$$;

-- Categorized renderer on attribute `attr`: categories (value, label, symbol) where
-- each symbol was made with the name = its position (0, 1, …) in the array.
CREATE OR REPLACE FUNCTION indoor._il_qml_categorized(attr text, vals text[], labels text[], symbols text[])
RETURNS text
LANGUAGE sql IMMUTABLE STRICT
AS $$
  SELECT indoor._il_qml_document(format(
    '<renderer-v2 type="categorizedSymbol" attr="%s" symbollevels="0" enableorderby="0" forceraster="0"><categories>%s</categories><symbols>%s</symbols><rotation/><sizescale/></renderer-v2>',
    indoor._il_xml_attr(attr),
    coalesce((SELECT string_agg(format('<category render="true" value="%s" label="%s" symbol="%s"/>',
                 indoor._il_xml_attr(v), indoor._il_xml_attr(l), n - 1), '' ORDER BY n)
              FROM unnest(vals, labels) WITH ORDINALITY AS c(v, l, n)), ''),
    coalesce(array_to_string(symbols, ''), '')))
$$;

-- Rule-based renderer: rules (QGIS expression, label), symbol i named i - 1.
CREATE OR REPLACE FUNCTION indoor._il_qml_rules(filters text[], labels text[], symbols text[])
RETURNS text
LANGUAGE sql IMMUTABLE STRICT
AS $$
  SELECT indoor._il_qml_document(format(
    '<renderer-v2 type="RuleRenderer" symbollevels="0" enableorderby="0" forceraster="0"><rules key="{7a1d0000-0000-4000-8000-000000000000}">%s</rules><symbols>%s</symbols></renderer-v2>',
    (SELECT string_agg(format('<rule key="{7a1d0000-0000-4000-8000-%s}" filter="%s" label="%s" symbol="%s"/>',
                 lpad(n::text, 12, '0'), indoor._il_xml_attr(f), indoor._il_xml_attr(l), n - 1), '' ORDER BY n)
     FROM unnest(filters, labels) WITH ORDINALITY AS r(f, l, n)),
    array_to_string(symbols, '')))
$$;

-- The room palette (ColorBrewer Set3-like, 12 colours, r,g,b,a), picked by space id.
CREATE OR REPLACE FUNCTION indoor._il_space_color(space_id integer, kind text, alpha integer DEFAULT 200)
RETURNS text
LANGUAGE sql IMMUTABLE
AS $$
  SELECT CASE
    WHEN kind = 'stair' THEN '255,127,0,' || alpha      -- stairs orange
    WHEN kind = 'slope' THEN '255,217,47,' || alpha     -- slopes yellow
    ELSE (ARRAY['141,211,199', '190,186,218', '128,177,211', '179,222,105', '252,205,229', '188,128,189',
                '204,235,197', '255,237,111', '166,206,227', '178,223,138', '251,154,153', '202,178,214'])
         [1 + ((coalesce(space_id, 0) % 12 + 12) % 12)] || ',' || alpha
  END
$$;

-- The QML of one layer of a dataset (spaces and walkable voxels list that dataset's spaces).
CREATE OR REPLACE FUNCTION indoor._il_layer_qml(dataset_id integer, layer text)
RETURNS text
LANGUAGE plpgsql STABLE
AS $$
DECLARE
  vals text[]; labels text[]; syms text[];
  edge_filters text[] := ARRAY[
    '"graph" = ''connectivity'' AND "wheelchair"', '"graph" = ''connectivity'' AND NOT "wheelchair"',
    '"graph" = ''navigation'' AND "wheelchair"', '"graph" = ''navigation'' AND NOT "wheelchair"'];
  edge_labels text[] := ARRAY['connectivity', 'connectivity, not for wheelchairs', 'navigation', 'navigation, not for wheelchairs'];
BEGIN
  CASE layer
  WHEN 'spaces', 'walkable_voxels' THEN
    -- Rooms coloured by space (categorized on the space id), stairs orange; the voxels
    -- of a space share its colour.
    SELECT array_agg(s.id::text ORDER BY s.id), array_agg(format('%s %s', s.kind, s.id) ORDER BY s.id),
           array_agg(CASE WHEN layer = 'spaces'
                          THEN indoor._il_qml_symbol((row_number - 1)::text, 'fill', indoor._il_space_color(s.id, s.kind, 170))
                          ELSE indoor._il_qml_symbol((row_number - 1)::text, 'marker', indoor._il_space_color(s.id, s.kind, 255), 1.2) END
                     ORDER BY s.id)
      INTO vals, labels, syms
    FROM (SELECT sp.*, row_number() OVER (ORDER BY sp.id) FROM indoor.space sp WHERE sp.dataset_id = _il_layer_qml.dataset_id) s;
    RETURN indoor._il_qml_categorized(CASE WHEN layer = 'spaces' THEN 'id' ELSE 'space_id' END,
                                      coalesce(vals, '{}'), coalesce(labels, '{}'), coalesce(syms, '{}'));
  WHEN 'doors' THEN
    -- Doors red.
    RETURN indoor._il_qml_single(indoor._il_qml_symbol('0', 'marker', '227,26,28,255', 3.4));
  WHEN 'stair_nodes' THEN
    -- Stairs orange.
    RETURN indoor._il_qml_single(indoor._il_qml_symbol('0', 'marker', '255,127,0,255', 3.4));
  WHEN 'nodes', 'connectivity_nodes', 'navigation_nodes' THEN
    -- Nodes by kind: space blue, door red, stair orange, subspace white.
    RETURN indoor._il_qml_categorized('kind',
      ARRAY['space', 'door', 'stair', 'subspace'], ARRAY['space', 'door', 'stair', 'subspace'],
      ARRAY[indoor._il_qml_symbol('0', 'marker', '31,120,180,255', 3.0),
            indoor._il_qml_symbol('1', 'marker', '227,26,28,255', 3.0),
            indoor._il_qml_symbol('2', 'marker', '255,127,0,255', 3.0),
            indoor._il_qml_symbol('3', 'marker', '255,255,255,255', 2.4)]);
  WHEN 'edges', 'connectivity_edges', 'navigation_edges' THEN
    -- Edges by graph (connectivity purple, navigation blue); not for wheelchairs dashed.
    RETURN indoor._il_qml_rules(edge_filters, edge_labels,
      ARRAY[indoor._il_qml_symbol('0', 'line', '106,61,154,255', 0.5),
            indoor._il_qml_symbol('1', 'line', '106,61,154,255', 0.5, true),
            indoor._il_qml_symbol('2', 'line', '31,120,180,255', 0.8),
            indoor._il_qml_symbol('3', 'line', '31,120,180,255', 0.8, true)]);
  WHEN 'wall_voxels' THEN
    -- Walls dark grey, small.
    RETURN indoor._il_qml_single(indoor._il_qml_symbol('0', 'marker', '90,90,90,255', 1.0));
  ELSE
    RAISE EXCEPTION 'indoor._il_layer_qml: unknown layer %', layer;
  END CASE;
END
$$;

-- Insert the default style of every layer of a dataset (replacing earlier ones).
CREATE OR REPLACE FUNCTION indoor.publish_styles(dataset_id integer)
RETURNS integer
LANGUAGE plpgsql
AS $$
DECLARE
  ds_name text;
  sch text;
  n integer;
BEGIN
  -- The layers must exist: they are made by publish_layers.
  SELECT d.name INTO ds_name FROM indoor.dataset d WHERE d.id = publish_styles.dataset_id;
  IF ds_name IS NULL THEN
    RAISE EXCEPTION 'indoor.publish_styles: no published dataset with id %', publish_styles.dataset_id;
  END IF;
  sch := indoor._il_layer_schema(ds_name);
  IF to_regnamespace(sch) IS NULL THEN
    RAISE EXCEPTION 'indoor.publish_styles: schema % does not exist', sch USING HINT = 'run indoor.publish_layers first';
  END IF;

  -- Forget the earlier styles of these layers, so exactly one default remains each.
  DELETE FROM public.layer_styles s WHERE s.f_table_catalog = current_database() AND s.f_table_schema = sch;

  -- One default style per layer; QGIS matches on catalog (database), schema, table, geometry column and type.
  INSERT INTO public.layer_styles (f_table_catalog, f_table_schema, f_table_name, f_geometry_column,
                                   stylename, styleqml, useasdefault, description, type)
  SELECT current_database(), sch, l.layer, 'geom',
         l.layer || ' (indoorload)', XMLPARSE(DOCUMENT indoor._il_layer_qml(publish_styles.dataset_id, l.layer)), true,
         format('indoorload default style of %s.%s (thesis figure colours)', sch, l.layer),
         -- type NULL matches any: QGIS 3.22 asks for type 'Unknown geometry' while it
         -- opens a layer whose URI names no geometry type (measured), and 'Point' etc. otherwise.
         NULL
  FROM indoor.layer_names() l;
  GET DIAGNOSTICS n = ROW_COUNT;
  RETURN n;
END
$$;
COMMENT ON FUNCTION indoor.publish_styles(integer) IS
  'publish_styles(dataset_id) -> number of styles. Writes the default QGIS style (QML, useasdefault = true) of every layer made by indoor.publish_layers into public.layer_styles: spaces categorized by space id, doors red, stairs orange, subspace nodes white, edges by graph with edges closed to wheelchairs (contract "Tables": wheelchair) dashed.';
