-- Storeys as first-class data (issue 15; rule: src/storeys/mod.rs).
--
-- `indoor.storey` holds the storeys of each dataset, derived once per run
-- from the floor heights of its rooms, corridors and halls (levels chained
-- by `storeys.gap`, half-levels under `storeys.min_height`). Each storey owns
-- a band of heights [z_min, z_max): the bands of a dataset are contiguous and
-- cover every height, so anything at floor-level height z has exactly one
-- storey. Spaces, doors, stair ends, nodes and edges reference their storey;
-- stairs and ramps (spaces and edges) the two storeys they join
-- (`storey` at the bottom, `storey_to` at the top).

-- One row per storey of a dataset; id 0, 1, 2 … from the lowest (= `plot --storey N`).
CREATE TABLE indoor.storey (
    dataset_id integer NOT NULL,
    id         integer NOT NULL,
    level      integer NOT NULL,
    half_level boolean NOT NULL DEFAULT false,
    name       text NOT NULL,
    floor_z    double precision NOT NULL,
    ceiling_z  double precision,
    z_min      double precision NOT NULL,
    z_max      double precision NOT NULL,
    n_spaces   integer NOT NULL DEFAULT 0,
    PRIMARY KEY (dataset_id, id),
    CHECK (z_min < z_max)
);
COMMENT ON TABLE indoor.storey IS
  'Storeys of a dataset (issue 15): id 0.. from the lowest, level = floor number (a half-level carries the number of the storey below), name ("0", "1", "half-level +0.5 m"), floor elevation (lowest floor of the level), ceiling (median floor + clear height), the band [z_min, z_max) of floor-level heights it owns. Rule and parameters: storeys.gap, storeys.min_height (src/storeys).';

-- The storey references: own storey, and for stairs/ramps the storey of their top.
ALTER TABLE indoor.space ADD COLUMN storey integer, ADD COLUMN storey_to integer;
ALTER TABLE indoor.door ADD COLUMN storey integer;
ALTER TABLE indoor.stair_end ADD COLUMN storey integer;
ALTER TABLE indoor.node ADD COLUMN storey integer;
ALTER TABLE indoor.edge ADD COLUMN storey integer, ADD COLUMN storey_to integer;
COMMENT ON COLUMN indoor.space.storey IS 'indoor.storey id of the floor (stairs, ramps: of their bottom).';
COMMENT ON COLUMN indoor.space.storey_to IS 'indoor.storey id of the top of a stair or ramp; = storey for other spaces.';
COMMENT ON COLUMN indoor.edge.storey IS 'indoor.storey id of the lower end.';
COMMENT ON COLUMN indoor.edge.storey_to IS 'indoor.storey id of the upper end (differs from storey on stairs and ramps between storeys).';
-- The functions (indoor.storey_at, indoor.assign_storeys) are in sql/34_storeys.sql,
-- reinstalled with the other routine files (src/db/install.rs).
