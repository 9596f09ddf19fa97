-- V6: which text of each function/view file of sql/ is installed (src/db/install.rs).
-- The tables are the migrations' business; the functions and views in sql/ are
-- installed again, in one transaction, whenever a file's text differs from the
-- one recorded here.
CREATE TABLE indoor.sql_version (
    file         text PRIMARY KEY,               -- e.g. '02_extraction.sql'
    hash         text NOT NULL,                  -- FNV-1a 64 of the file's text, hex
    installed_at timestamptz NOT NULL DEFAULT now(),
    installed_by text NOT NULL                   -- 'indoorload <version>'
);
COMMENT ON TABLE indoor.sql_version IS
  'Function and view files of indoorload (sql/*.sql) installed in this database, with the hash of their text; indoorload reinstalls a file set whose hash changed.';
