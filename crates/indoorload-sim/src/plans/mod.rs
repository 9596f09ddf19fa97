//! Random building plans of kinds no other generator here makes: corridors
//! round corners and through junctions, double doors into halls, halls with
//! columns, low partitions and desks, suites, store rooms and doors beside
//! corners. A plan is named `plan:<family>:<seed>` and becomes an ordinary
//! scene file ([`scene_toml`]), walked through every door it means to be
//! walked.
//!
//! Each family is a function of its seed alone, so a seed list names the
//! same buildings on every machine.

mod emit;
mod families;
mod layout;
mod route;
mod tiling;
mod walls;

pub use layout::Plan;

/// A family of plans.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// L-, T- and U-shaped corridors with rooms on every leg.
    Corridors,
    /// A corridor ending in a hall through a double door.
    Halls,
}

impl Family {
    /// Every family.
    pub const ALL: [Family; 2] = [Family::Corridors, Family::Halls];

    /// Its name in `plan:<family>:<seed>`.
    pub fn name(self) -> &'static str {
        match self {
            Family::Corridors => "corridors",
            Family::Halls => "halls",
        }
    }
}

/// `plan:<family>:<seed>` → the family and the seed.
pub fn parse(name: &str) -> Option<(Family, u64)> {
    let rest = name.strip_prefix("plan:")?;
    let (f, seed) = rest.split_once(':')?;
    let family = Family::ALL.into_iter().find(|x| x.name() == f)?;
    Some((family, seed.parse().ok()?))
}

/// Draws tried for one seed before giving up (a draw is redrawn when two
/// walls nearly meet, leaving a sliver, or when the walk cannot pass).
const ATTEMPTS: u64 = 40;
/// The shortest wall piece a draw may have.
const SLIVER: f64 = 0.4;

/// Draw number `attempt` of `family` with `seed`.
fn draw(family: Family, seed: u64, attempt: u64) -> Plan {
    let mut g = families::Gen::new(format!("plan:{}:{seed}", family.name()), seed, attempt);
    match family {
        Family::Corridors => families::corridors(&mut g),
        Family::Halls => families::halls(&mut g),
    }
    g.plan
}

/// A drawn plan as a scene file, or why that draw is unusable.
fn try_scene(p: &Plan) -> Result<String, String> {
    if let Some(q) = tiling::pieces(p).iter().find(|q| q.length() < SLIVER) {
        return Err(format!("{}: a {:.2} m sliver of wall at {:?}", p.name, q.length(), q.from));
    }
    let w = walls::walls(p)?;
    let walk = route::walk(p, &w)?;
    Ok(emit::scene(p, &w, &walk))
}

/// The plan of `family` with `seed` and its scene file: the first usable draw.
pub fn plan_and_scene(family: Family, seed: u64) -> Result<(Plan, String), String> {
    let mut last = String::new();
    for attempt in 0..ATTEMPTS {
        let p = draw(family, seed, attempt);
        match try_scene(&p) {
            Ok(text) => return Ok((p, text)),
            Err(e) => last = e,
        }
    }
    Err(format!("plan:{}:{seed}: no usable draw in {ATTEMPTS} (last: {last})", family.name()))
}

/// The plan of `family` drawn with `seed`.
pub fn plan(family: Family, seed: u64) -> Result<Plan, String> {
    plan_and_scene(family, seed).map(|p| p.0)
}

/// The scene file of `plan:<family>:<seed>`, or what makes it impossible.
pub fn scene_toml(family: Family, seed: u64) -> Result<String, String> {
    plan_and_scene(family, seed).map(|p| p.1)
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn names_parse_and_refuse_what_is_not_a_plan() {
        assert_eq!(parse("plan:halls:7"), Some((Family::Halls, 7)));
        assert_eq!(parse("plan:corridors:12"), Some((Family::Corridors, 12)));
        assert_eq!(parse("plan:house:1"), None);
        assert_eq!(parse("plan:halls:x"), None);
        assert_eq!(parse("office"), None);
    }

    #[test]
    fn a_seed_draws_the_same_plan_and_another_seed_another() {
        let a = scene_toml(Family::Corridors, 3).unwrap();
        assert_eq!(a, scene_toml(Family::Corridors, 3).unwrap());
        assert_ne!(a, scene_toml(Family::Corridors, 4).unwrap());
    }

    /// Every plan of the seeds the quality pools use is a valid scene whose
    /// walk passes every door it means to walk (the simulator checks that
    /// the walk goes through no wall, leaf or furniture).
    #[test]
    fn every_plan_of_the_pooled_seeds_is_a_valid_scene_walked_through_its_doors() {
        for family in Family::ALL {
            for seed in 1..=12 {
                let (p, text) = plan_and_scene(family, seed).unwrap_or_else(|e| panic!("{e}"));
                let name = format!("plan:{}:{seed}", family.name());
                let prep = crate::Prepared::new(&text, &name).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
                let scanner = prep.scanner(&crate::SimOptions::default()).unwrap();
                let (_, walked) = prep.truth(&scanner).unwrap();
                let want = p.doors.iter().filter(|d| d.walked()).count();
                assert_eq!(walked.len(), want, "{name}: walked {walked:?}");
            }
        }
    }
}
