//! GeoJSON export: one FeatureCollection holding every space, door, node and
//! edge of a [`NavModel`], for QGIS / GDAL.
//!
//! Shape (RFC 7946 except for the CRS): coordinates stay in the dataset's CRS
//! (not reprojected to WGS 84) and are 3D (`[x, y, z]`; space polygons at
//! `floor_z`). For an EPSG SRID the collection carries the GeoJSON-2008
//! `crs` member (`urn:ogc:def:crs:EPSG::N`), which GDAL reads, so QGIS puts
//! the layer in the right CRS instead of assuming WGS 84; a local SRID gets
//! none. Polygon rings are closed, exteriors counter-clockwise, holes
//! clockwise (RFC 7946 §3.1.6); a space with one polygon is a `Polygon`,
//! otherwise a `MultiPolygon`. Every feature has the properties `layer`
//! (`space`, `door`, `node`, `edge`), `id` and its table's columns, and a
//! feature id `"<layer>_<id>"`. Features are ordered by layer, then id.

use std::collections::HashMap;
use std::io::{BufWriter, Write};

use serde_json::{Value, json};

use super::GmlError;
use super::layers::edge_line;
use super::options::GmlOptions;
use super::error::unique_ids;
use super::plan::{checked_polygon, finite};
use crate::model::{NavModel, Polygon2};

/// Write `model` as one GeoJSON FeatureCollection to `out`.
///
/// # Errors
/// Duplicate ids, non-finite coordinates or rings with fewer than 3 distinct
/// points (found before anything is written), or an I/O error.
///
/// # Examples
/// ```
/// use indoorload::indoorgml::write_geojson;
/// use indoorload::model::*;
/// let model = NavModel {
///     dataset: "d".into(),
///     nodes: vec![Node { id: 7, graph: GraphKind::Navigation, kind: NodeKind::Subspace,
///         space_id: Some(1), door_id: None, pos: [1.0, 2.0, 0.0] }],
///     ..Default::default()
/// };
/// let mut out = Vec::new();
/// write_geojson(&model, &mut out).unwrap();
/// let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
/// assert_eq!(v["features"][0]["geometry"]["coordinates"], serde_json::json!([1.0, 2.0, 0.0]));
/// assert_eq!(v["features"][0]["properties"]["kind"], "subspace");
/// ```
pub fn write_geojson(model: &NavModel, out: impl Write) -> Result<(), GmlError> {
    let features = features(model)?;
    let mut out = BufWriter::new(out);
    let mut head = serde_json::Map::new();
    head.insert("type".into(), json!("FeatureCollection"));
    head.insert("name".into(), json!(model.dataset));
    if model.srid > 0 && model.srid <= GmlOptions::default().max_epsg_srid {
        head.insert(
            "crs".into(),
            json!({"type": "name", "properties": {"name": format!("urn:ogc:def:crs:EPSG::{}", model.srid)}}),
        );
    }
    let head = serde_json::to_string(&Value::Object(head))?;
    // open the object, drop its closing brace, then stream the features
    out.write_all(&head.as_bytes()[..head.len() - 1])?;
    out.write_all(b",\"features\":[")?;
    for (i, f) in features.enumerate() {
        out.write_all(if i == 0 { b"\n" } else { b",\n" })?;
        serde_json::to_writer(&mut out, &f)?;
    }
    out.write_all(b"\n]}\n")?;
    out.flush()?;
    Ok(())
}

/// Closed 3D rings of a normalised polygon at height `z`.
fn rings(p: &Polygon2, z: f64) -> Vec<Vec<[f64; 3]>> {
    std::iter::once(&p.exterior)
        .chain(&p.holes)
        .map(|r| r.iter().chain(r.first()).map(|q| [q[0], q[1], z]).collect())
        .collect()
}

fn feature(layer: &str, id: i64, geometry: Value, mut properties: serde_json::Map<String, Value>) -> Value {
    let mut props = serde_json::Map::new();
    props.insert("layer".into(), json!(layer));
    props.insert("id".into(), json!(id));
    props.append(&mut properties);
    json!({"type": "Feature", "id": format!("{layer}_{id}"), "geometry": geometry, "properties": props})
}

fn props(v: Value) -> serde_json::Map<String, Value> {
    match v {
        Value::Object(m) => m,
        _ => unreachable!("properties are built as objects"),
    }
}

/// Check the model and return its features in output order.
fn features(model: &NavModel) -> Result<impl Iterator<Item = Value> + '_, GmlError> {
    unique_ids("space", model.spaces.iter().map(|s| s.id))?;
    unique_ids("door", model.doors.iter().map(|d| d.id))?;
    unique_ids("node", model.nodes.iter().map(|n| n.id))?;
    unique_ids("edge", model.edges.iter().map(|e| e.id))?;
    let mut spaces = Vec::with_capacity(model.spaces.len());
    for s in &model.spaces {
        finite("space", s.id, "floor_z", &[s.floor_z])?;
        let mut polys = Vec::with_capacity(s.polygons.len());
        for (k, p) in s.polygons.iter().enumerate() {
            polys.push(rings(&checked_polygon(s.id, k, p)?, s.floor_z));
        }
        let geometry = match polys.len() {
            0 => Value::Null,
            1 => json!({"type": "Polygon", "coordinates": polys[0]}),
            _ => json!({"type": "MultiPolygon", "coordinates": polys}),
        };
        spaces.push((s.id, geometry, s));
    }
    for d in &model.doors {
        finite("door", d.id, "center", &d.center)?;
    }
    for n in &model.nodes {
        finite("node", n.id, "pos", &n.pos)?;
    }
    for e in &model.edges {
        finite("edge", e.id, "line", &e.line.concat())?;
    }
    spaces.sort_by_key(|s| s.0);
    let mut doors: Vec<_> = model.doors.iter().collect();
    doors.sort_by_key(|d| d.id);
    let mut nodes: Vec<_> = model.nodes.iter().collect();
    nodes.sort_by_key(|n| n.id);
    let mut edges: Vec<_> = model.edges.iter().collect();
    edges.sort_by_key(|e| e.id);

    let spaces = spaces.into_iter().map(|(id, geometry, s)| {
        let p = json!({"kind": s.kind.as_str(), "class": s.class(), "floor_z": s.floor_z,
                       "height_m": s.height_m, "area_m2": s.area_m2});
        feature("space", id, geometry, props(p))
    });
    let doors = doors.into_iter().map(|d| {
        let p = json!({"width_m": d.width_m, "height_m": d.height_m, "method": d.method,
                       "space_a": d.space_a, "space_b": d.space_b,
                       "normal_x": d.normal.map(|n| n[0]), "normal_y": d.normal.map(|n| n[1])});
        feature("door", d.id, json!({"type": "Point", "coordinates": d.center}), props(p))
    });
    let nodes = nodes.into_iter().map(|n| {
        let p = json!({"graph": n.graph.as_str(), "kind": n.kind.as_str(),
                       "space_id": n.space_id, "door_id": n.door_id});
        feature("node", n.id, json!({"type": "Point", "coordinates": n.pos}), props(p))
    });
    let pos: HashMap<i64, [f64; 3]> = model.nodes.iter().map(|n| (n.id, n.pos)).collect();
    let edges = edges.into_iter().map(move |e| {
        let p = json!({"graph": e.graph.as_str(), "source": e.source, "target": e.target,
                       "cost": e.cost, "reverse_cost": e.reverse_cost, "wheelchair": e.wheelchair});
        let line = edge_line(e, &pos);
        let geometry = if line.len() >= 2 { json!({"type": "LineString", "coordinates": line}) } else { Value::Null };
        feature("edge", e.id, geometry, props(p))
    });
    Ok(spaces.chain(doors).chain(nodes).chain(edges))
}
