-- V7: one rule for dataset names, in SQL as in Rust (src/db/mod.rs check_name):
-- a plain identifier (ASCII letter or underscore, then letters, digits,
-- underscores; at most 63 characters), unique regardless of case (the names
-- `Scan` and `scan` would share the QGIS layer schema ds_scan).

-- Databases of earlier builds may hold names differing only by case: the
-- oldest keeps its name, the others get `_<id>` appended (they had lost their
-- layer schema to the other one already; `indoorload process` re-publishes it).
DO $$
DECLARE
  r record;
BEGIN
  FOR r IN
    SELECT d.id, d.name FROM indoor.dataset d
    WHERE d.name IS NOT NULL
      AND EXISTS (SELECT 1 FROM indoor.dataset o WHERE lower(o.name) = lower(d.name) AND o.id < d.id)
  LOOP
    UPDATE indoor.dataset SET name = left(r.name, 63 - length('_' || r.id)) || '_' || r.id WHERE id = r.id;
    RAISE NOTICE 'dataset % (id %) renamed to %: its name differed only by case from an older dataset',
      r.name, r.id, left(r.name, 63 - length('_' || r.id)) || '_' || r.id;
  END LOOP;
END
$$;

CREATE UNIQUE INDEX dataset_name_ci ON indoor.dataset (lower(name));
ALTER TABLE indoor.dataset ADD CONSTRAINT dataset_name_rule
  CHECK (name ~ '^[A-Za-z_][A-Za-z0-9_]{0,62}$' AND pending_name ~ '^[A-Za-z_][A-Za-z0-9_]{0,62}$') NOT VALID;
COMMENT ON INDEX indoor.dataset_name_ci IS 'Dataset names are unique regardless of case (they name the layer schema ds_<lower(name)>).';
