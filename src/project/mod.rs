//! A QGIS project per dataset, stored in the database where QGIS looks for
//! "projects in PostgreSQL" (`public.qgis_projects`: `name` text primary key,
//! `metadata` jsonb, `content` bytea holding the zipped `.qgz`; the layout
//! QGIS 3.22 creates itself, measured). In QGIS: Browser → PostgreSQL → the
//! database → `public` → the project named like the dataset.
//!
//! The project ([`qgs`]) has
//! * a group per storey of `indoor.storey` (`Storey 0`, `Storey 1`,
//!   `half-level +0.5 m` …), holding the dataset's layer views filtered to
//!   that storey ([`filter`]: `"storey" = N`; spaces and edges, which may join
//!   two storeys, `"storey" <= N AND "storey_to" >= N`); only the lowest
//!   storey's group is switched on, so floors do not cover each other;
//! * each layer with its default style from `public.layer_styles`
//!   (sql/31_styles.sql), door widths labelled in cm and spaces by kind and id;
//! * the map themes `connectivity` (spaces, doors, the connectivity graph),
//!   `navigation` (voxels, spaces, doors, the navigation graph; the layers
//!   switched on when the project opens) and `wheelchair` (spaces, doors and
//!   only the navigation edges a wheelchair can use).
//!
//! [`qgs`] is pure (text in, text out); [`db`] reads what it needs and writes
//! the row, inside the caller's transaction.

pub mod db;
pub mod gpkg;
pub mod zip;

use crate::storeys::Storey;

/// How QGIS reaches the database (no password: QGIS asks, or uses `~/.pgpass`).
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    /// Host name, address or socket directory.
    pub host: String,
    /// Port.
    pub port: u16,
    /// Database.
    pub dbname: String,
    /// User.
    pub user: String,
}

impl Connection {
    /// The connection of a `postgres://` URL (or key=value string), without its password.
    pub fn from_url(url: &str) -> Result<Self, crate::db::DbError> {
        let c = crate::db::conninfo(url)?;
        let user = c.user.unwrap_or_else(|| "postgres".into());
        Ok(Connection {
            host: c.host.or(c.hostaddr).unwrap_or_else(|| "localhost".into()),
            port: c.port.unwrap_or(5432),
            dbname: c.dbname.unwrap_or_else(|| user.clone()),
            user,
        })
    }
}

/// The dataset's CRS as QGIS writes it in a project (from `spatial_ref_sys`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Crs {
    /// PostGIS SRID.
    pub srid: i32,
    /// `EPSG:28992`, or `indoorload:990001` for the local CRS.
    pub authid: String,
    /// WKT (`srtext`).
    pub wkt: String,
    /// PROJ string (`proj4text`).
    pub proj4: String,
    /// Name.
    pub description: String,
}

/// One layer of a storey group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectLayer {
    /// Name in the layer tree (and the id suffix).
    pub name: &'static str,
    /// The view of schema `ds_<name>` it shows (its default style too).
    pub view: &'static str,
    /// QGIS geometry class: `Point`, `Line`, `Polygon`.
    pub geometry: &'static str,
    /// WKB type of the view's typmod.
    pub wkb: &'static str,
    /// Its rows may join two storeys (`storey`..`storey_to`).
    pub spans: bool,
    /// A further filter (QGIS expression / SQL), ANDed with the storey's.
    pub extra: Option<&'static str>,
    /// Map themes it is visible in.
    pub themes: &'static [&'static str],
}

/// The map themes of the project.
pub const THEMES: [&str; 3] = ["connectivity", "navigation", "wheelchair"];

/// The layers of every storey group, top of the tree (drawn last) first.
pub const LAYERS: &[ProjectLayer] = &[
    ProjectLayer { name: "doors", view: "doors", geometry: "Point", wkb: "PointZ", spans: false, extra: None, themes: &["connectivity", "navigation", "wheelchair"] },
    ProjectLayer { name: "stair_nodes", view: "stair_nodes", geometry: "Point", wkb: "PointZ", spans: false, extra: None, themes: &["connectivity", "navigation"] },
    ProjectLayer { name: "navigation_nodes", view: "navigation_nodes", geometry: "Point", wkb: "PointZ", spans: false, extra: None, themes: &["navigation", "wheelchair"] },
    ProjectLayer { name: "connectivity_nodes", view: "connectivity_nodes", geometry: "Point", wkb: "PointZ", spans: false, extra: None, themes: &["connectivity"] },
    ProjectLayer { name: "navigation_edges", view: "navigation_edges", geometry: "Line", wkb: "LineStringZ", spans: true, extra: None, themes: &["navigation"] },
    ProjectLayer { name: "wheelchair_edges", view: "navigation_edges", geometry: "Line", wkb: "LineStringZ", spans: true, extra: Some("\"wheelchair\""), themes: &["wheelchair"] },
    ProjectLayer { name: "connectivity_edges", view: "connectivity_edges", geometry: "Line", wkb: "LineStringZ", spans: true, extra: None, themes: &["connectivity"] },
    ProjectLayer { name: "wall_voxels", view: "wall_voxels", geometry: "Point", wkb: "PointZ", spans: false, extra: None, themes: &["navigation", "wheelchair"] },
    ProjectLayer { name: "walkable_voxels", view: "walkable_voxels", geometry: "Point", wkb: "PointZ", spans: false, extra: None, themes: &["navigation"] },
    ProjectLayer { name: "spaces", view: "spaces", geometry: "Polygon", wkb: "MultiPolygonZ", spans: true, extra: None, themes: &["connectivity", "navigation", "wheelchair"] },
];

/// Everything [`qgs`] needs.
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectSpec {
    /// Dataset name (the project's name).
    pub dataset: String,
    /// Its layer schema `ds_<name>`.
    pub schema: String,
    /// How QGIS connects.
    pub connection: Connection,
    /// The CRS.
    pub crs: Crs,
    /// Storeys, lowest first.
    pub storeys: Vec<Storey>,
    /// QML document of each view's default style (view name, QML).
    pub styles: Vec<(String, String)>,
    /// Map extent to open at: xmin, ymin, xmax, ymax.
    pub extent: [f64; 4],
}

/// The filter of `layer` on storey `storey` (a QGIS provider subset string).
///
/// # Examples
/// ```
/// use indoorload::project::{filter, LAYERS};
/// assert_eq!(filter(&LAYERS[0], 1), "\"storey\" = 1");
/// assert_eq!(filter(&LAYERS[5], 0), "\"storey\" <= 0 AND \"storey_to\" >= 0 AND \"wheelchair\"");
/// ```
pub fn filter(layer: &ProjectLayer, storey: i32) -> String {
    let mut f = if layer.spans { format!("\"storey\" <= {storey} AND \"storey_to\" >= {storey}") } else { format!("\"storey\" = {storey}") };
    if let Some(x) = layer.extra {
        f += " AND ";
        f += x;
    }
    f
}

/// The layer-tree group name of a storey: `Storey 0`, or the half-level's name.
pub fn group_name(s: &Storey) -> String {
    if s.half_level { s.name.clone() } else { format!("Storey {}", s.name) }
}

/// Id of `layer` in the group of storey `storey`: `indoorload_s1_doors`.
/// (QGIS 3.22 replaces a layer id of 10 characters or fewer by a new one when
/// it reads a project, measured, which breaks the map themes' references.)
pub fn layer_id(layer: &ProjectLayer, storey: i32) -> String {
    format!("indoorload_s{storey}_{}", layer.name)
}

/// XML-escape text or an attribute value.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}

fn quote_conn(v: &str) -> String {
    format!("'{}'", v.replace('\\', "\\\\").replace('\'', "\\'"))
}

/// The postgres-provider data source of `layer` on storey `storey`.
pub fn datasource(spec: &ProjectSpec, layer: &ProjectLayer, storey: i32) -> String {
    let c = &spec.connection;
    format!(
        "dbname={} host={} port={} user={} sslmode=disable key='id' srid={} type={} checkPrimaryKeyUnicity='0' table=\"{}\".\"{}\" (geom) sql={}",
        quote_conn(&c.dbname),
        c.host,
        c.port,
        quote_conn(&c.user),
        spec.crs.srid,
        layer.wkb,
        spec.schema,
        layer.view,
        filter(layer, storey)
    )
}

/// The CRS as QGIS writes it. An EPSG CRS goes by its authid and PROJ string
/// only: QGIS 3.22 reads PostGIS's WKT (with TOWGS84) as a custom CRS without
/// an SRID (measured); others (the local engineering CRS) by their WKT.
fn srs_xml(crs: &Crs) -> String {
    let wkt = if crs.authid.starts_with("EPSG:") { "" } else { crs.wkt.as_str() };
    format!(
        "<spatialrefsys><wkt>{}</wkt><proj4>{}</proj4><srsid>0</srsid><srid>{}</srid><authid>{}</authid><description>{}</description><projectionacronym></projectionacronym><ellipsoidacronym></ellipsoidacronym><geographicflag>false</geographicflag></spatialrefsys>",
        esc(wkt),
        esc(&crs.proj4),
        crs.srid,
        esc(&crs.authid),
        esc(&crs.description)
    )
}

fn extent_xml(tag: &str, e: &[f64; 4]) -> String {
    format!("<{tag}><xmin>{}</xmin><ymin>{}</ymin><xmax>{}</xmax><ymax>{}</ymax></{tag}>", e[0], e[1], e[2], e[3])
}

/// The inside of a QML document (`<qgis …>INSIDE</qgis>`): renderer, blend modes, opacity.
pub(crate) fn qml_inner(qml: &str) -> &str {
    let Some(start) = qml.find("<qgis") else { return "" };
    let rest = &qml[start..];
    let Some(open_end) = rest.find('>') else { return "" };
    if rest[..open_end].ends_with('/') {
        return "";
    }
    let body = &rest[open_end + 1..];
    match body.rfind("</qgis>") {
        Some(e) => &body[..e],
        None => "",
    }
}

/// Simple labelling on a QGIS expression (text 8 pt dark grey with a white halo).
/// `placement`: 0 around a point, 1 over the point (polygons: at their centre).
pub(crate) fn labeling_xml(expression: &str, placement: u8) -> String {
    format!(
        concat!(
            "<labeling type=\"simple\"><settings calloutType=\"simple\">",
            "<text-style fieldName=\"{}\" isExpression=\"1\" fontFamily=\"Sans Serif\" namedStyle=\"Regular\" fontSize=\"8\" fontSizeUnit=\"Point\" fontWeight=\"50\" fontItalic=\"0\" textColor=\"40,40,40,255\" textOpacity=\"1\" multilineHeight=\"1\" blendMode=\"0\" previewBkgrdColor=\"255,255,255,255\" capitalization=\"0\" allowHtml=\"0\">",
            "<text-buffer bufferDraw=\"1\" bufferSize=\"0.7\" bufferSizeUnits=\"MM\" bufferColor=\"255,255,255,255\" bufferOpacity=\"1\" bufferNoFill=\"1\" bufferJoinStyle=\"128\" bufferBlendMode=\"0\"/>",
            "</text-style>",
            "<text-format wrapChar=\"\" multilineAlign=\"3\" formatNumbers=\"0\" decimals=\"3\" plussign=\"0\"/>",
            "<placement placement=\"{}\" dist=\"1\" offsetUnits=\"MM\" distUnits=\"MM\" quadOffset=\"4\" priority=\"5\" placementFlags=\"10\" centroidWhole=\"0\" centroidInside=\"1\" fitInPolygonOnly=\"0\" overrunDistance=\"0\" repeatDistance=\"0\"/>",
            "<rendering drawLabels=\"1\" obstacle=\"1\" obstacleFactor=\"1\" obstacleType=\"1\" displayAll=\"1\" upsidedownLabels=\"0\" labelPerPart=\"0\" mergeLines=\"0\" scaleVisibility=\"0\" fontLimitPixelSize=\"0\" limitNumLabels=\"0\" maxNumLabels=\"2000\" minFeatureSize=\"0\" zIndex=\"0\"/>",
            "</settings></labeling>"
        ),
        esc(expression),
        placement
    )
}

/// The label expression of a layer, if it has labels: door widths in cm, spaces by kind and id.
pub fn label_expression(layer: &ProjectLayer) -> Option<&'static str> {
    match layer.name {
        "doors" => Some("CASE WHEN \"width_m\" IS NULL THEN '? cm' ELSE to_string(round(\"width_m\" * 100)) || ' cm' END"),
        "spaces" => Some("\"kind\" || ' ' || to_string(\"id\")"),
        _ => None,
    }
}

/// The project document (`.qgs`, QGIS 3.22).
pub fn qgs(spec: &ProjectSpec) -> String {
    let srs = srs_xml(&spec.crs);
    let style = |view: &str| spec.styles.iter().find(|(v, _)| v == view).map(|(_, q)| qml_inner(q)).unwrap_or("");
    let lowest = spec.storeys.first().map_or(0, |s| s.id);
    let mut tree = String::new();
    let mut layers = String::new();
    let mut order = String::new();
    for s in &spec.storeys {
        let on = if s.id == lowest { "Qt::Checked" } else { "Qt::Unchecked" };
        tree += &format!("<layer-tree-group name=\"{}\" checked=\"{on}\" expanded=\"1\"><customproperties><Option/></customproperties>", esc(&group_name(s)));
        for l in LAYERS {
            let id = layer_id(l, s.id);
            let src = datasource(spec, l, s.id);
            let checked = if l.themes.contains(&"navigation") { "Qt::Checked" } else { "Qt::Unchecked" };
            tree += &format!(
                "<layer-tree-layer id=\"{id}\" name=\"{}\" source=\"{}\" providerKey=\"postgres\" checked=\"{checked}\" expanded=\"0\" legend_exp=\"\" patch_size=\"-1,-1\" legend_split_behavior=\"0\"><customproperties><Option/></customproperties></layer-tree-layer>",
                l.name,
                esc(&src)
            );
            let label = label_expression(l);
            layers += &format!(
                "<maplayer type=\"vector\" geometry=\"{}\" wkbType=\"{}\" labelsEnabled=\"{}\" styleCategories=\"AllStyleCategories\" minScale=\"100000000\" maxScale=\"0\" hasScaleBasedVisibilityFlag=\"0\" readOnly=\"0\" autoRefreshEnabled=\"0\" autoRefreshTime=\"0\" refreshOnNotifyEnabled=\"0\" refreshOnNotifyMessage=\"\" simplifyDrawingHints=\"1\" simplifyAlgorithm=\"0\" simplifyDrawingTol=\"1\" simplifyLocal=\"1\" simplifyMaxScale=\"1\" symbologyReferenceScale=\"-1\" legendPlaceholderImage=\"\">{}<id>{id}</id><datasource>{}</datasource><keywordList><value></value></keywordList><layername>{}</layername><srs>{srs}</srs><provider encoding=\"\">postgres</provider>{}{}<customproperties><Option/></customproperties></maplayer>",
                l.geometry,
                l.wkb,
                u8::from(label.is_some()),
                extent_xml("extent", &spec.extent),
                esc(&src),
                l.name,
                style(l.view),
                label.map(|e| labeling_xml(e, if l.geometry == "Polygon" { 1 } else { 0 })).unwrap_or_default()
            );
            order += &format!("<layer id=\"{id}\"/>");
        }
        tree += "</layer-tree-group>";
    }
    let mut themes = String::new();
    for t in THEMES {
        themes += &format!("<visibility-preset name=\"{t}\" has-checked-group-info=\"0\" has-expanded-info=\"0\">");
        for s in &spec.storeys {
            for l in LAYERS.iter().filter(|l| l.themes.contains(&t)) {
                themes += &format!("<layer id=\"{}\" visible=\"1\" style=\"default\" expanded=\"0\"/>", layer_id(l, s.id));
            }
        }
        themes += "</visibility-preset>";
    }
    let title = format!("indoorload dataset {}", spec.dataset);
    format!(
        concat!(
            "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n",
            "<qgis projectname=\"{title}\" version=\"3.22.16-Białowieża\">",
            "<homePath path=\"\"/><title>{title}</title>",
            "<autotransaction active=\"0\"/><evaluateDefaultValues active=\"0\"/><trust active=\"0\"/>",
            "<projectCrs>{srs}</projectCrs>",
            "<layer-tree-group><customproperties><Option/></customproperties>{tree}<custom-order enabled=\"0\"/></layer-tree-group>",
            "<relations/>",
            "<mapcanvas name=\"theMapCanvas\" annotationsVisible=\"1\"><units>meters</units>{extent}<rotation>0</rotation><destinationsrs>{srs}</destinationsrs><rendermaptile>0</rendermaptile><expressionContextScope/></mapcanvas>",
            "<projectlayers>{layers}</projectlayers>",
            "<layerorder>{order}</layerorder>",
            "<properties><Measurement><DistanceUnits type=\"QString\">meters</DistanceUnits><AreaUnits type=\"QString\">m2</AreaUnits></Measurement><PositionPrecision><Automatic type=\"bool\">false</Automatic><DecimalPlaces type=\"int\">2</DecimalPlaces></PositionPrecision></properties>",
            "<visibility-presets>{themes}</visibility-presets>",
            "<projectMetadata><identifier></identifier><parentidentifier></parentidentifier><language></language><type></type><title>{title}</title><abstract>{abstract}</abstract><links/><author>indoorload</author></projectMetadata>",
            "</qgis>\n"
        ),
        title = esc(&title),
        srs = srs,
        tree = tree,
        extent = extent_xml("extent", &spec.extent),
        layers = layers,
        order = order,
        themes = themes,
        abstract = esc(&format!(
            "Layers of schema {} by storey ({}), written by indoorload; map themes connectivity, navigation, wheelchair.",
            spec.schema,
            spec.storeys.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")
        )),
    )
}

/// The project as a `.qgz` (a ZIP holding `<dataset>.qgs`).
pub fn qgz(spec: &ProjectSpec) -> Vec<u8> {
    let doc = qgs(spec);
    zip::stored_zip(&[(&format!("{}.qgs", spec.dataset), doc.as_bytes())])
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::storeys::{Floor, StoreyParams, derive};

    fn spec() -> ProjectSpec {
        ProjectSpec {
            dataset: "demo".into(),
            schema: "ds_demo".into(),
            connection: Connection::from_url("postgres://postgres:secret@127.0.0.1:5433/indoorload").unwrap(),
            crs: Crs { srid: 28992, authid: "EPSG:28992".into(), ..Default::default() },
            storeys: derive(&[Floor { z: 0.0, height: 2.6 }, Floor { z: 3.0, height: 2.6 }], &StoreyParams::default()),
            styles: vec![("doors".into(), "<qgis version=\"3.22.0\"><renderer-v2 type=\"singleSymbol\"/><layerOpacity>1</layerOpacity></qgis>".into())],
            extent: [0.0, 0.0, 10.0, 5.0],
        }
    }

    #[test]
    fn one_group_per_storey_with_every_layer_filtered_to_it() {
        let s = spec();
        let doc = qgs(&s);
        let x = roxmltree_free_count(&doc, "<layer-tree-group name=\"Storey ");
        assert_eq!(x, 2);
        assert_eq!(roxmltree_free_count(&doc, "<maplayer "), 2 * LAYERS.len());
        assert!(doc.contains("<layer-tree-group name=\"Storey 0\" checked=\"Qt::Checked\""));
        assert!(doc.contains("<layer-tree-group name=\"Storey 1\" checked=\"Qt::Unchecked\""));
        assert!(doc.contains("table=&quot;ds_demo&quot;.&quot;doors&quot; (geom) sql=&quot;storey&quot; = 1"), "storey filter");
        // The style is spliced in, the password is not anywhere.
        assert!(doc.contains("<renderer-v2 type=\"singleSymbol\"/><layerOpacity>1</layerOpacity><labeling"));
        assert!(!doc.contains("secret"));
        assert!(doc.contains("port=5433") && doc.contains("dbname=&apos;indoorload&apos;"));
        for t in THEMES {
            assert!(doc.contains(&format!("<visibility-preset name=\"{t}\"")), "{t}");
        }
        // Door widths labelled in cm.
        assert!(doc.contains("round(&quot;width_m&quot; * 100)) || &apos; cm&apos;"));
    }

    #[test]
    fn half_levels_name_their_group() {
        let mut s = spec();
        s.storeys = derive(&[Floor { z: 0.0, height: 2.6 }, Floor { z: 0.9, height: 2.0 }], &StoreyParams::default());
        assert_eq!(group_name(&s.storeys[1]), "half-level +0.9 m");
        assert!(qgs(&s).contains("<layer-tree-group name=\"half-level +0.9 m\""));
    }

    #[test]
    fn qml_inside_is_the_renderer() {
        assert_eq!(qml_inner("<qgis a=\"1\"><r/></qgis>"), "<r/>");
        assert_eq!(qml_inner("<?xml version=\"1.0\"?><qgis><r/><b>0</b></qgis>"), "<r/><b>0</b>");
        assert_eq!(qml_inner("<qgis/>"), "");
        assert_eq!(qml_inner("nothing"), "");
    }

    #[test]
    fn qgz_is_a_zip_of_the_document() {
        let z = qgz(&spec());
        assert_eq!(&z[..4], b"PK\x03\x04");
        assert!(z.windows(8).any(|w| w == b"demo.qgs"));
    }

    fn roxmltree_free_count(doc: &str, needle: &str) -> usize {
        doc.matches(needle).count()
    }
}
