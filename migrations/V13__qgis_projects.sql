-- QGIS "projects in PostgreSQL" (issue 15): the table QGIS itself creates when a
-- project is saved to PostgreSQL (QGIS 3.22, measured: name text primary key,
-- metadata jsonb with last_modified_time / last_modified_user, content bytea =
-- the zipped .qgz). indoorload writes one project per dataset, named like the
-- dataset (src/project); indoor.drop_layers deletes it with the dataset's layers.
CREATE TABLE IF NOT EXISTS public.qgis_projects (
    name     text PRIMARY KEY,
    metadata jsonb,
    content  bytea
);
COMMENT ON TABLE public.qgis_projects IS
  'QGIS projects stored in the database (QGIS: Project > Open From > PostgreSQL; Browser > PostgreSQL). indoorload writes one per dataset (name = dataset name, metadata.indoorload_dataset).';
