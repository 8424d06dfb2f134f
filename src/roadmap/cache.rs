//! Roadmap cache files: a versioned binary file keyed by a hash of the design and the build
//! settings. A file whose magic, version, key or length does not match is reported and
//! rebuilt, never trusted. Beside them, the wfs estimate W of each design
//! ([`load_or_estimate_wfs`], JSON).
//!
//! Layout (little endian): magic `FIVEBAR-ROADMAP`, u32 version, u64 key, f64 epsilon, f64
//! radius, f64 threshold, u64 n_nodes, u64 n_directed, then nodes (n × 6 f64), node clearances
//! (n f64; upper ends of the brackets), node clearance lower ends (n f64; version 3), CSR
//! offsets (n + 1 u32), neighbours (u32), lengths (f32), keep mask (u8 per
//! undirected edge, in `undirected_edges` order), the edge clearance brackets (lo then hi, f64
//! per undirected edge; version 2), the output-crossing flags (u8 per undirected edge; version
//! 4), and a trailing u64 FNV-1a checksum of everything before
//! it.
//!
//! Why one file (631 lines, 300 of them tests): the writer and the reader of the layout above
//! must agree field by field; kept side by side, a field added to one and not the other shows
//! in the same diff, and the corruption tests exercise both.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use super::graph::RadiusGraph;
use crate::model::Design;

const MAGIC: &[u8; 15] = b"FIVEBAR-ROADMAP";
/// Format version; bump on any change of layout or meaning.
/// Version 3: the graph holds only chords that follow C, edges crossing I have bracket
/// [0, 0], node clearances are brackets. Version 4: the output-crossing flag per edge.
/// Version 5: the same layout; the chart sample's cells reach half their corner spread
/// (another sample for the same settings). Version 6: the same layout; the clearance
/// homotopies start from a hub (`nag::critical::hub`): the same clearances to rounding, which
/// can still move an edge that sits at the threshold. Version 7: the same layout; affine
/// distance paths that reach t = 0 unrefined are refined in the projective chart instead of
/// by the affine endgame (`nag::critical`), and the line hub is chosen by steps
/// (`roadmap::clearance`): the same clearances to rounding. Version 8: the same layout; paths
/// of a distance solve that end on the same solution are separated and the missing critical
/// points completed (`nag::critical::duplicates`): a completed point can lower a clearance.
pub const VERSION: u32 = 8;

/// A built roadmap as stored.
#[derive(Clone, Debug)]
pub struct CachedRoadmap {
    /// ε.
    pub epsilon: f64,
    /// The threshold T the keep mask is for.
    pub threshold: f64,
    /// The radius graph.
    pub graph: RadiusGraph,
    /// D(c) per node: the upper end of its bracket (within the accelerated bracket width of
    /// the exact value, or exact).
    pub node_clearance: Vec<f64>,
    /// Lower ends of the node brackets.
    pub node_clearance_lo: Vec<f64>,
    /// Undirected edges kept at T.
    pub keep: Vec<bool>,
    /// Clearance bracket per undirected edge (re-thresholding needs no solve outside them).
    pub edge_clearance: super::graph::EdgeClearance,
    /// Per undirected edge: it crosses an output singularity (for the output and io modes).
    pub crosses_output: Vec<bool>,
}

/// Why a cache file was not used.
#[derive(Debug, thiserror::Error)]
pub enum CacheError {
    /// No file.
    #[error("no cache file at {0}")]
    Missing(String),
    /// I/O failure.
    #[error("cannot read cache file {path}: {reason}")]
    Io {
        /// File.
        path: String,
        /// Reason.
        reason: std::io::Error,
    },
    /// Not a roadmap file, another version, another design or settings, or damaged.
    #[error("cache file {path} is stale or corrupt: {why}")]
    Stale {
        /// File.
        path: String,
        /// What did not match.
        why: String,
    },
}

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The key of a design and build settings (every number that changes the result).
pub fn cache_key(design: &Design, settings: &[f64]) -> u64 {
    let p = design.params();
    let mut bytes = Vec::new();
    for v in p.to_array().iter().chain(settings) {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    bytes.extend_from_slice(&VERSION.to_le_bytes());
    // A new release may build differently with the same settings: never reuse its files.
    bytes.extend_from_slice(env!("CARGO_PKG_VERSION").as_bytes());
    fnv1a(&bytes)
}

/// Bytes of a file with `n` nodes and `m` directed edges (`None` on overflow).
fn expected_len(n: usize, m: usize) -> Option<usize> {
    let header = MAGIC.len() + 4 + 8 + 3 * 8 + 2 * 8;
    let per_node = 6 * 8 + 2 * 8 + 4;
    let per_directed = 4 + 4;
    let per_undirected = 1 + 2 * 8 + 1;
    header
        .checked_add(n.checked_mul(per_node)?)?
        .checked_add(4)?
        .checked_add(m.checked_mul(per_directed)?)?
        .checked_add((m / 2).checked_mul(per_undirected)?)?
        .checked_add(8)
}

/// Whether the CSR arrays describe a symmetric graph without loops: offsets start at 0, never
/// decrease and end at m; each row's neighbours are in range and strictly increasing; every
/// edge i → j has its j → i; lengths are finite and ≥ 0.
fn csr_is_consistent(offsets: &[u32], neighbors: &[u32], lengths: &[f32]) -> bool {
    let n = offsets.len() - 1;
    if offsets[0] != 0 || offsets[n] as usize != neighbors.len() {
        return false;
    }
    if offsets.windows(2).any(|w| w[1] < w[0]) {
        return false;
    }
    if lengths.iter().any(|l| !(l.is_finite() && *l >= 0.0)) {
        return false;
    }
    let row = |i: usize| &neighbors[offsets[i] as usize..offsets[i + 1] as usize];
    (0..n).all(|i| {
        let r = row(i);
        r.windows(2).all(|w| w[0] < w[1])
            && r.iter().all(|&j| {
                let j = j as usize;
                j < n && j != i && row(j).binary_search(&(i as u32)).is_ok()
            })
    })
}

/// Writes a roadmap.
pub fn save(path: &Path, key: u64, r: &CachedRoadmap) -> std::io::Result<()> {
    let g = &r.graph;
    let mut b = Vec::new();
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    b.extend_from_slice(&key.to_le_bytes());
    for v in [r.epsilon, g.radius, r.threshold] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend_from_slice(&(g.nodes.len() as u64).to_le_bytes());
    b.extend_from_slice(&(g.neighbors.len() as u64).to_le_bytes());
    for z in &g.nodes {
        for v in z {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    for v in r.node_clearance.iter().chain(&r.node_clearance_lo) {
        b.extend_from_slice(&v.to_le_bytes());
    }
    for v in &g.offsets {
        b.extend_from_slice(&v.to_le_bytes());
    }
    for v in &g.neighbors {
        b.extend_from_slice(&v.to_le_bytes());
    }
    for v in &g.lengths {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend(r.keep.iter().map(|&k| u8::from(k)));
    for v in r.edge_clearance.lo.iter().chain(&r.edge_clearance.hi) {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend(r.crosses_output.iter().map(|&k| u8::from(k)));
    let sum = fnv1a(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    write_atomically(path, &b)
}

/// Writes `bytes` to a temporary file beside `path` named for this process and call, then
/// renames it over `path`: a crash never leaves a half file in place, and two writers (the
/// app and the CLI, two builds) never share a temporary file.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    static CALLS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.{call}.tmp", std::process::id()));
    let written = std::fs::File::create(&tmp).and_then(|mut f| f.write_all(bytes));
    if let Err(e) = written {
        std::fs::remove_file(&tmp).ok();
        return Err(e);
    }
    std::fs::rename(&tmp, path).inspect_err(|_| {
        std::fs::remove_file(&tmp).ok();
    })
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        let s = self.b.get(self.at..self.at + n)?;
        self.at += n;
        Some(s)
    }
    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }
    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    fn f64(&mut self) -> Option<f64> {
        Some(f64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    fn f64s(&mut self, n: usize) -> Option<Vec<f64>> {
        (0..n).map(|_| self.f64()).collect()
    }
    fn bools(&mut self, n: usize) -> Option<Vec<bool>> {
        Some(self.take(n)?.iter().map(|&v| v != 0).collect())
    }
    fn f32(&mut self) -> Option<f32> {
        Some(f32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }
}

/// Reads a roadmap written for `key`.
pub fn load(path: &Path, key: u64) -> Result<CachedRoadmap, CacheError> {
    let name = path.display().to_string();
    if !path.exists() {
        return Err(CacheError::Missing(name));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(|reason| CacheError::Io {
            path: name.clone(),
            reason,
        })?;
    let stale = |why: &str| CacheError::Stale {
        path: name.clone(),
        why: why.to_owned(),
    };
    if bytes.len() < MAGIC.len() + 8 || &bytes[..MAGIC.len()] != MAGIC {
        return Err(stale("not a roadmap file"));
    }
    let (body, tail) = bytes.split_at(bytes.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(tail.try_into().expect("8 bytes")) {
        return Err(stale("checksum mismatch"));
    }
    let mut r = Reader {
        b: body,
        at: MAGIC.len(),
    };
    let short = || stale("truncated");
    let version = r.u32().ok_or_else(short)?;
    if version != VERSION {
        return Err(stale(&format!(
            "format version {version}, expected {VERSION}"
        )));
    }
    if r.u64().ok_or_else(short)? != key {
        return Err(stale("built for another design or other settings"));
    }
    let epsilon = r.f64().ok_or_else(short)?;
    let radius = r.f64().ok_or_else(short)?;
    let threshold = r.f64().ok_or_else(short)?;
    let n = usize::try_from(r.u64().ok_or_else(short)?).map_err(|_| short())?;
    let m = usize::try_from(r.u64().ok_or_else(short)?).map_err(|_| short())?;
    // The counts must account for the file's length exactly before anything is allocated
    // for them (a damaged header must not ask for terabytes).
    if m % 2 != 0 || expected_len(n, m) != Some(bytes.len()) {
        return Err(stale(
            "the node and edge counts do not match the file's length",
        ));
    }
    let mut nodes = Vec::with_capacity(n);
    for _ in 0..n {
        let mut z = [0.0; 6];
        for v in &mut z {
            *v = r.f64().ok_or_else(short)?;
        }
        nodes.push(z);
    }
    let node_clearance = r.f64s(n).ok_or_else(short)?;
    let node_clearance_lo = r.f64s(n).ok_or_else(short)?;
    let offsets = (0..=n)
        .map(|_| r.u32())
        .collect::<Option<Vec<_>>>()
        .ok_or_else(short)?;
    let neighbors = (0..m)
        .map(|_| r.u32())
        .collect::<Option<Vec<_>>>()
        .ok_or_else(short)?;
    let lengths = (0..m)
        .map(|_| r.f32())
        .collect::<Option<Vec<_>>>()
        .ok_or_else(short)?;
    let keep = r.bools(m / 2).ok_or_else(short)?;
    let lo = r.f64s(m / 2).ok_or_else(short)?;
    let hi = r.f64s(m / 2).ok_or_else(short)?;
    let edge_clearance = super::graph::EdgeClearance { lo, hi };
    let crosses_output = r.bools(m / 2).ok_or_else(short)?;
    if r.at != body.len() {
        return Err(stale("trailing bytes"));
    }
    if !csr_is_consistent(&offsets, &neighbors, &lengths) {
        return Err(stale("inconsistent graph"));
    }
    if nodes.iter().flatten().any(|v| !v.is_finite()) || !(epsilon > 0.0 && radius > 0.0) {
        return Err(stale("non-finite nodes or a non-positive ε or radius"));
    }
    Ok(CachedRoadmap {
        epsilon,
        threshold,
        graph: RadiusGraph {
            nodes,
            offsets,
            neighbors,
            lengths,
            radius,
        },
        node_clearance,
        node_clearance_lo,
        keep,
        edge_clearance,
        crosses_output,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_roadmap() -> CachedRoadmap {
        let nodes: Vec<[f64; 6]> = (0..5)
            .map(|i| [f64::from(i) * 0.5, 0.0, 1.0, 0.0, 1.0, 0.0])
            .collect();
        let graph = RadiusGraph::build(nodes, 0.75);
        let m = graph.n_edges();
        CachedRoadmap {
            epsilon: 0.1,
            threshold: 0.3,
            node_clearance: vec![0.5; 5],
            node_clearance_lo: vec![0.4; 5],
            keep: (0..m).map(|k| k % 2 == 0).collect(),
            edge_clearance: super::super::graph::EdgeClearance {
                lo: (0..m).map(|k| 0.1 * k as f64).collect(),
                hi: (0..m).map(|k| 0.2 * k as f64).collect(),
            },
            crosses_output: (0..m).map(|k| k % 3 == 0).collect(),
            graph,
        }
    }

    #[test]
    fn round_trip_and_rejections() {
        let dir = std::env::temp_dir().join(format!("fivebar-cache-{}", std::process::id()));
        let path = dir.join("r.bin");
        let r = sample_roadmap();
        save(&path, 42, &r).unwrap();
        let back = load(&path, 42).unwrap();
        assert_eq!(back.graph.nodes, r.graph.nodes);
        assert_eq!(back.graph.neighbors, r.graph.neighbors);
        assert_eq!(back.keep, r.keep);
        assert_eq!(back.crosses_output, r.crosses_output);
        assert_eq!(back.edge_clearance, r.edge_clearance);
        assert!(matches!(load(&path, 43), Err(CacheError::Stale { .. })));
        // Flip one byte in the middle: the checksum catches it.
        let mut bytes = std::fs::read(&path).unwrap();
        let mid = bytes.len() / 2;
        bytes[mid] ^= 1;
        std::fs::write(&path, &bytes).unwrap();
        assert!(matches!(load(&path, 42), Err(CacheError::Stale { .. })));
        // Damage with a valid checksum: decreasing offsets, a huge node count.
        let valid = {
            save(&path, 42, &r).unwrap();
            std::fs::read(&path).unwrap()
        };
        let resum = |mut b: Vec<u8>| {
            let end = b.len() - 8;
            let sum = fnv1a(&b[..end]);
            b[end..].copy_from_slice(&sum.to_le_bytes());
            b
        };
        let header = MAGIC.len() + 4 + 8 + 24;
        let n = r.graph.nodes.len();
        let offsets_at = header + 16 + n * 64;
        let mut bad = valid.clone();
        bad[offsets_at + 4..offsets_at + 8].copy_from_slice(&1000u32.to_le_bytes());
        std::fs::write(&path, resum(bad)).unwrap();
        let e = load(&path, 42).unwrap_err();
        assert!(e.to_string().contains("inconsistent graph"), "{e}");
        let mut huge = valid.clone();
        huge[header..header + 8].copy_from_slice(&(u64::MAX / 2).to_le_bytes());
        std::fs::write(&path, resum(huge)).unwrap();
        let e = load(&path, 42).unwrap_err();
        assert!(e.to_string().contains("do not match"), "{e}");
        // No temporary file is left beside the cache.
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        std::fs::write(&path, b"garbage").unwrap();
        assert!(matches!(load(&path, 42), Err(CacheError::Stale { .. })));
        assert!(matches!(
            load(&dir.join("none.bin"), 42),
            Err(CacheError::Missing(_))
        ));
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// Where a roadmap came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Provenance {
    /// Loaded from this file.
    Loaded(PathBuf),
    /// Built (and saved to this file); the reason the cache was not used.
    Built {
        /// The file written.
        path: PathBuf,
        /// Why no cached file was used (missing, stale, corrupt).
        reason: String,
    },
}

/// Version of the wfs files; bump when the bottleneck search changes what it finds.
pub const WFS_VERSION: u32 = 5;

/// The wfs estimate of `design` (with the build's seed) from `cache_dir`, or searched and
/// saved there (`DESIGN-KEY.wfs.json`, keyed by the design's dimensions, the seed, the search
/// settings and [`WFS_VERSION`]). W depends on nothing else, so every roadmap of the design
/// with ε derived from W shares it. An unreadable or mismatched file is searched again.
pub fn load_or_estimate_wfs(
    design: &Design,
    options: &super::build::BuildOptions,
    cache_dir: &Path,
    progress: &mut (dyn FnMut(&str) + Send),
) -> Result<crate::manifold::wfs::WfsEstimate, super::build::BuildError> {
    let w = crate::manifold::wfs::WfsOptions {
        stop: options.wfs_stop,
        ..crate::manifold::wfs::WfsOptions::default()
    };
    let key = cache_key(
        design,
        &[
            f64::from(WFS_VERSION),
            options.seed as f64,
            w.stop.key(),
            w.max_rounds as f64,
        ],
    );
    let path = cache_dir.join(format!(
        "{}-{key:016x}.wfs.json",
        design.name().replace(['/', ' ', '\\'], "_")
    ));
    if let Ok(text) = std::fs::read_to_string(&path)
        && let Ok(est) = serde_json::from_str::<crate::manifold::wfs::WfsEstimate>(&text)
    {
        progress(&format!("loaded W = {:?} from {}", est.w, path.display()));
        return Ok(est);
    }
    let est = super::build::estimate_design_wfs(design, options, progress)?;
    let saved = std::fs::create_dir_all(cache_dir).and_then(|()| {
        let tmp = path.with_extension(format!("tmp{}", std::process::id()));
        std::fs::write(&tmp, serde_json::to_string(&est).unwrap_or_default())?;
        std::fs::rename(tmp, &path)
    });
    match saved {
        Ok(()) => progress(&format!("saved W to {}", path.display())),
        Err(e) => progress(&format!("could not save W to {}: {e}", path.display())),
    }
    Ok(est)
}

/// The file of the roadmap of `design` built with `options` in `cache_dir`, and its key.
pub fn roadmap_file(
    design: &Design,
    options: &super::build::BuildOptions,
    cache_dir: &Path,
) -> (PathBuf, u64) {
    let key = cache_key(
        design,
        &[
            options.epsilon.unwrap_or(f64::NAN),
            options.factor,
            options.threshold.unwrap_or(f64::NAN),
            options.seed as f64,
            options.min_mode_fraction,
            options.accel_spacing,
            f64::from(u8::from(options.general_sampler)),
            f64::from(u8::from(options.follow_c)),
            // ε is derived from W, which depends on the bottleneck search's stop rule.
            options.wfs_stop.key(),
        ],
    );
    let path = cache_dir.join(format!(
        "{}-{key:016x}.roadmap",
        design.name().replace(['/', ' ', '\\'], "_")
    ));
    (path, key)
}

/// Saves a roadmap just built with `options` where [`load_or_build`] looks for it (what
/// `fivebar build` does, so that `plan`, `render` and `demo` reuse it).
pub fn save_built(
    design: &Design,
    options: &super::build::BuildOptions,
    cache_dir: &Path,
    built: super::build::Built,
) -> std::io::Result<PathBuf> {
    let (path, key) = roadmap_file(design, options, cache_dir);
    save(&path, key, &CachedRoadmap::from_built(built))?;
    Ok(path)
}

/// Load the roadmap of `design` with `options` from `cache_dir`, or build and save it.
/// A stale or corrupt file is rebuilt (the reason is in the provenance), never trusted.
/// `control` reports progress and can cancel the build.
pub fn load_or_build(
    design: &Design,
    options: &super::build::BuildOptions,
    cache_dir: &Path,
    progress: &mut (dyn FnMut(&str) + Send),
    control: &super::graph::Control,
) -> Result<(CachedRoadmap, Provenance), super::build::BuildError> {
    options.validate()?;
    let (path, key) = roadmap_file(design, options, cache_dir);
    let reason = match load(&path, key) {
        Ok(r) => return Ok((r, Provenance::Loaded(path))),
        Err(e) => e.to_string(),
    };
    progress(&format!("{reason}; building the roadmap"));
    let wfs = match options.epsilon {
        Some(_) => None,
        None => Some(load_or_estimate_wfs(design, options, cache_dir, progress)?),
    };
    let built = super::build::build_roadmap_from(design, options, wfs, progress, control)?;
    let r = CachedRoadmap::from_built(built);
    match save(&path, key, &r) {
        Ok(()) => progress(&format!("saved the roadmap to {}", path.display())),
        Err(e) => progress(&format!(
            "could not save the roadmap to {}: {e}",
            path.display()
        )),
    }
    Ok((r, Provenance::Built { path, reason }))
}

impl CachedRoadmap {
    /// The stored form of a build.
    pub fn from_built(built: super::build::Built) -> Self {
        Self {
            epsilon: built.report.epsilon,
            threshold: built.report.threshold,
            graph: built.graph,
            node_clearance: built.node_clearance.hi,
            node_clearance_lo: built.node_clearance.lo,
            keep: built.keep,
            edge_clearance: built.edge_clearance,
            crosses_output: built.crosses_output,
        }
    }

    /// The roadmap pruned at another threshold from the stored brackets: every decided edge
    /// is reused; only edges whose bracket contains `threshold` are settled again (the
    /// accelerated bracket, then exact end points and interiors, [`super::prune`]). Returns
    /// the number of exact solves (end points and interiors) that took.
    pub fn with_threshold(
        &self,
        design: &Design,
        threshold: f64,
        options: &super::build::BuildOptions,
        control: &super::graph::Control,
    ) -> Result<(CachedRoadmap, usize), crate::nag::critical::CriticalError> {
        options
            .parallelism
            .install(|| self.rethreshold_stages(design, threshold, options, control))
    }

    /// The work of [`CachedRoadmap::with_threshold`], on the pool it installed.
    fn rethreshold_stages(
        &self,
        design: &Design,
        threshold: f64,
        options: &super::build::BuildOptions,
        control: &super::graph::Control,
    ) -> Result<(CachedRoadmap, usize), crate::nag::critical::CriticalError> {
        let (_, undecided) = super::graph::rethreshold(&self.edge_clearance, threshold);
        let mut edge_clearance = self.edge_clearance.clone();
        let mut nodes = super::prune::Brackets {
            lo: self.node_clearance_lo.clone(),
            hi: self.node_clearance.clone(),
        };
        let mut exact_solves = 0;
        let keep = if undecided.is_empty() {
            super::graph::rethreshold(&edge_clearance, threshold).0
        } else {
            let solvers = super::prune::Solvers::new(design, options.seed)?;
            let accel = (options.accel_spacing > 0.0).then(|| {
                super::accel::AccelClearance::new(design, options.accel_spacing * self.epsilon)
            });
            let mut stats = super::prune::EdgeStats::default();
            let keep = super::prune::settle_edges(
                &solvers,
                accel.as_ref(),
                &self.graph,
                &mut nodes,
                &[],
                &mut edge_clearance,
                threshold,
                control,
                &mut stats,
            );
            exact_solves = stats.node_solves + stats.solved;
            keep
        };
        Ok((
            CachedRoadmap {
                epsilon: self.epsilon,
                threshold,
                graph: self.graph.clone(),
                node_clearance: nodes.hi,
                node_clearance_lo: nodes.lo,
                keep,
                edge_clearance,
                crosses_output: self.crosses_output.clone(),
            },
            exact_solves,
        ))
    }
}
