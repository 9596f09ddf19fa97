//! PostgreSQL binary COPY: rows encoded into a buffer that is flushed to a
//! `COPY … FROM STDIN (FORMAT binary)` sink in ~1 MiB chunks.
//!
//! Binary COPY is the fastest way into PostgreSQL (FINDINGS: 0.93–1.4 M
//! PointZ rows/s on one connection). A geometry field is its EWKB.

use bytes::{BufMut, Bytes, BytesMut};
use futures_util::SinkExt;
use std::pin::Pin;
use std::future::Future;
use tokio_postgres::{Client, CopyInSink, Transaction};

/// A client or transaction that can start a COPY (tokio-postgres's
/// `GenericClient` lacks `copy_in`).
pub trait CopyIn: Sync {
    /// Start `sql` (a `COPY … FROM STDIN`).
    fn start_copy(&self, sql: &str) -> impl Future<Output = Result<CopyInSink<Bytes>, tokio_postgres::Error>> + Send;
}

impl CopyIn for Client {
    fn start_copy(&self, sql: &str) -> impl Future<Output = Result<CopyInSink<Bytes>, tokio_postgres::Error>> + Send {
        self.copy_in(sql)
    }
}

impl CopyIn for Transaction<'_> {
    fn start_copy(&self, sql: &str) -> impl Future<Output = Result<CopyInSink<Bytes>, tokio_postgres::Error>> + Send {
        self.copy_in(sql)
    }
}

const FLUSH_AT: usize = 1 << 20;

/// Rows of one binary COPY stream being encoded (no I/O: a pure buffer, so
/// encoding can run on a worker thread and the bytes be sent elsewhere).
pub struct CopyBuf {
    buf: BytesMut,
    rows: u64,
    scratch: Vec<u8>,
}

impl Default for CopyBuf {
    fn default() -> Self {
        Self::new()
    }
}

impl CopyBuf {
    /// A buffer that starts with the binary COPY signature and header.
    pub fn new() -> Self {
        let mut buf = BytesMut::with_capacity(FLUSH_AT + 4096);
        buf.put_slice(b"PGCOPY\n\xff\r\n\0");
        buf.put_i32(0);
        buf.put_i32(0);
        Self { buf, rows: 0, scratch: Vec::with_capacity(64) }
    }

    /// The encoded bytes so far, when at least ~1 MiB has accumulated.
    #[inline]
    pub fn take_full(&mut self) -> Option<Bytes> {
        (self.buf.len() >= FLUSH_AT).then(|| self.buf.split().freeze())
    }

    /// The rest of the stream including the trailer.
    pub fn take_last(&mut self) -> Bytes {
        self.buf.put_i16(-1);
        self.buf.split().freeze()
    }

    /// Begin a row with `n` fields.
    #[inline]
    pub fn row(&mut self, n: i16) {
        self.buf.put_i16(n);
        self.rows += 1;
    }

    /// An int4 field.
    #[inline]
    pub fn i32(&mut self, v: i32) {
        self.buf.put_i32(4);
        self.buf.put_i32(v);
    }

    /// An int8 field.
    #[inline]
    pub fn i64(&mut self, v: i64) {
        self.buf.put_i32(8);
        self.buf.put_i64(v);
    }

    /// An int2 field.
    #[inline]
    pub fn i16(&mut self, v: i16) {
        self.buf.put_i32(2);
        self.buf.put_i16(v);
    }

    /// A float8 field.
    #[inline]
    pub fn f64(&mut self, v: f64) {
        self.buf.put_i32(8);
        self.buf.put_f64(v);
    }

    /// A float4 field.
    #[inline]
    pub fn f32(&mut self, v: f32) {
        self.buf.put_i32(4);
        self.buf.put_f32(v);
    }

    /// A bool field.
    #[inline]
    pub fn bool(&mut self, v: bool) {
        self.buf.put_i32(1);
        self.buf.put_u8(v as u8);
    }

    /// A text field.
    pub fn text(&mut self, v: &str) {
        self.buf.put_i32(v.len() as i32);
        self.buf.put_slice(v.as_bytes());
    }

    /// A NULL field.
    #[inline]
    pub fn null(&mut self) {
        self.buf.put_i32(-1);
    }

    /// An optional float8 field.
    #[inline]
    pub fn opt_f64(&mut self, v: Option<f64>) {
        match v {
            Some(v) => self.f64(v),
            None => self.null(),
        }
    }

    /// An optional int4 field.
    #[inline]
    pub fn opt_i32(&mut self, v: Option<i32>) {
        match v {
            Some(v) => self.i32(v),
            None => self.null(),
        }
    }

    /// An optional text field.
    pub fn opt_text(&mut self, v: Option<&str>) {
        match v {
            Some(v) => self.text(v),
            None => self.null(),
        }
    }

    /// A geometry field given as EWKB.
    pub fn geom(&mut self, ewkb: &[u8]) {
        self.buf.put_i32(ewkb.len() as i32);
        self.buf.put_slice(ewkb);
    }

    /// A PointZ geometry field (no intermediate allocation).
    #[inline]
    pub fn point_z(&mut self, srid: i32, p: [f64; 3]) {
        self.scratch.clear();
        crate::db::codec::ewkb::point_z(&mut self.scratch, srid, p);
        self.buf.put_i32(self.scratch.len() as i32);
        self.buf.put_slice(&self.scratch);
    }

    /// Rows encoded so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }
}

/// The SQL of a binary COPY into `table (columns)` (trusted identifiers only).
pub fn copy_sql(table: &str, columns: &[&str]) -> String {
    format!("COPY {table} ({}) FROM STDIN (FORMAT binary)", columns.join(", "))
}

/// An open binary COPY into one table: a [`CopyBuf`] plus the server sink.
pub struct CopyWriter {
    sink: Pin<Box<CopyInSink<Bytes>>>,
    buf: CopyBuf,
}

impl std::ops::Deref for CopyWriter {
    type Target = CopyBuf;
    fn deref(&self) -> &CopyBuf {
        &self.buf
    }
}

impl std::ops::DerefMut for CopyWriter {
    fn deref_mut(&mut self) -> &mut CopyBuf {
        &mut self.buf
    }
}

impl CopyWriter {
    /// Start `COPY table (columns) FROM STDIN (FORMAT binary)`.
    /// `table` and `columns` must be trusted identifiers (never user input).
    pub async fn start<C: CopyIn>(client: &C, table: &str, columns: &[&str]) -> Result<Self, tokio_postgres::Error> {
        let sink = client.start_copy(copy_sql(table, columns).as_str()).await?;
        Ok(Self { sink: Box::pin(sink), buf: CopyBuf::new() })
    }

    /// Send the buffer when it is large enough. Call after each row (cheap).
    #[inline]
    pub async fn maybe_flush(&mut self) -> Result<(), tokio_postgres::Error> {
        if let Some(chunk) = self.buf.take_full() {
            self.sink.as_mut().send(chunk).await?;
        }
        Ok(())
    }

    /// Write the trailer and finish the COPY; returns the row count the server reports.
    pub async fn finish(mut self) -> Result<u64, tokio_postgres::Error> {
        let chunk = self.buf.take_last();
        self.sink.as_mut().send(chunk).await?;
        self.sink.as_mut().finish().await
    }
}

/// Stream pre-encoded chunks (from a [`CopyBuf`] on another thread) into a COPY.
pub async fn copy_chunks(client: &Client, sql: &str, mut rx: tokio::sync::mpsc::Receiver<Bytes>) -> Result<u64, tokio_postgres::Error> {
    let sink = client.copy_in::<_, Bytes>(sql).await?;
    let mut sink = Box::pin(sink);
    while let Some(chunk) = rx.recv().await {
        sink.as_mut().send(chunk).await?;
    }
    sink.as_mut().finish().await
}
