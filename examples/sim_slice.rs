//! Plan view of a horizontal slice of a LAS/LAZ cloud as a PGM image, for
//! eyeballing simulated scans.
//!
//! ```text
//! cargo run --release --example sim_slice -- CLOUD.laz OUT.pgm ZMIN ZMAX [PIXEL_M]
//! ```

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() < 4 {
        eprintln!("usage: sim_slice CLOUD.laz OUT.pgm ZMIN ZMAX [PIXEL_M]");
        std::process::exit(2);
    }
    let (zmin, zmax): (f64, f64) = (a[2].parse().unwrap(), a[3].parse().unwrap());
    let px: f64 = a.get(4).map_or(0.02, |s| s.parse().unwrap());
    let mut r = las::Reader::from_path(&a[0]).expect("readable cloud");
    let h = r.header().bounds();
    let (w, hgt) = (((h.max.x - h.min.x) / px) as usize + 1, ((h.max.y - h.min.y) / px) as usize + 1);
    let mut img = vec![0u32; w * hgt];
    for p in r.read_all().expect("points").points() {
        let p = p.expect("point");
        if p.z < zmin || p.z > zmax {
            continue;
        }
        let (i, j) = (((p.x - h.min.x) / px) as usize, ((h.max.y - p.y) / px) as usize);
        img[j.min(hgt - 1) * w + i.min(w - 1)] += 1;
    }
    let mut out = format!("P5\n{w} {hgt}\n255\n").into_bytes();
    out.extend(img.iter().map(|&c| if c == 0 { 255u8 } else { (200u32.saturating_sub(c * 20)) as u8 }));
    std::fs::write(&a[1], out).expect("write");
}
