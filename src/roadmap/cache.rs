//! Roadmap cache files: a [`Roadmap`] as a versioned binary file keyed by a hash of the design
//! and the build settings, and the load-or-build policy ([`load_or_build`]). A file whose
//! magic, version, key or length does not match is reported and rebuilt, never trusted. The
//! wfs estimate W that a build derives ε from is cached where W lives
//! ([`crate::manifold::wfs_cache`]).
//!
//! Layout (little endian): magic `FIVEBAR-ROADMAP`, u32 version, u64 key, f64 epsilon, f64
//! radius, f64 threshold, u64 n_nodes, u64 n_directed, then nodes (n × 6 f64), node clearances
//! (n f64; upper ends of the brackets), node clearance lower ends (n f64; version 3), CSR
//! offsets (n + 1 u32), neighbours (u32), lengths (f32), keep mask (u8 per
//! undirected edge, in `undirected_edges` order), the edge clearance brackets (lo then hi, f64
//! per undirected edge; version 2), the output-crossing flags (u8 per undirected edge; version
//! 4), and a trailing u64 checksum of everything before it ([`crate::store::checksum`]:
//! FNV-1a's step on 8-byte words; version 9).
//!
//! Loading is one read of the file, arrays decoded a slice at a time, and checks linear in
//! the file (the checksum, the counts against the length, the CSR's symmetry by one cursor
//! per row).
//!
//! Why the writer and the reader share one file: they must agree field by field; kept side by
//! side, a field added to one and not the other shows in the same diff, and the corruption
//! tests exercise both.

use std::path::{Path, PathBuf};

use super::build::{BuildError, BuildOptions, build_roadmap_from};
use super::graph::RadiusGraph;
use super::prune::Brackets;
use super::roadmap::Roadmap;
use crate::manifold::wfs_cache::load_or_estimate_wfs;
use crate::model::Design;
use crate::progress::Control;
use crate::store::{checksum, file_stem, key_of, write_atomically};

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
/// Version 9: the same layout; the checksum is FNV-1a's step on 8-byte words (byte-wise
/// FNV-1a took a quarter of a paper-scale load).
pub const VERSION: u32 = 9;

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

/// The key of a design and build settings (every number that changes the result).
pub fn cache_key(design: &Design, settings: &[f64]) -> u64 {
    let numbers: Vec<f64> = design
        .params()
        .to_array()
        .iter()
        .chain(settings)
        .copied()
        .collect();
    key_of(&numbers, VERSION)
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
/// decrease and end at m; each row's neighbours are in range, not the row itself, and
/// strictly increasing; every edge i → j has its j → i; lengths are finite and ≥ 0. Linear in
/// the edges: the rows' lower parts (neighbours j < i), taken in increasing i, must meet the
/// upper part of each row j in order, one cursor per row (the same walk as
/// [`RadiusGraph::undirected_index`]).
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
    let range = |i: usize| offsets[i] as usize..offsets[i + 1] as usize;
    let rows_ordered = (0..n).all(|i| {
        let r = &neighbors[range(i)];
        r.windows(2).all(|w| w[0] < w[1]) && r.iter().all(|&j| (j as usize) < n && j as usize != i)
    });
    if !rows_ordered {
        return false;
    }
    let mut cursor: Vec<usize> = (0..n)
        .map(|j| range(j).start + neighbors[range(j)].partition_point(|&k| (k as usize) < j))
        .collect();
    for i in 0..n {
        for &j in &neighbors[range(i)] {
            let j = j as usize;
            if j < i {
                let c = cursor[j];
                if c >= range(j).end || neighbors[c] as usize != i {
                    return false;
                }
                cursor[j] += 1;
            }
        }
    }
    (0..n).all(|j| cursor[j] == range(j).end)
}

/// Writes a roadmap.
pub fn save(path: &Path, key: u64, r: &Roadmap) -> std::io::Result<()> {
    let g = r.graph();
    let mut b = Vec::new();
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    b.extend_from_slice(&key.to_le_bytes());
    for v in [r.epsilon(), g.radius, r.threshold()] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend_from_slice(&(g.nodes.len() as u64).to_le_bytes());
    b.extend_from_slice(&(g.neighbors.len() as u64).to_le_bytes());
    for z in &g.nodes {
        for v in z {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    let nodes = r.node_clearance();
    for v in nodes.hi.iter().chain(&nodes.lo) {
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
    b.extend(r.keep().iter().map(|&k| u8::from(k)));
    let edges = r.edge_clearance();
    for v in edges.lo.iter().chain(&edges.hi) {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend(r.crosses_output().iter().map(|&k| u8::from(k)));
    let sum = checksum(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    write_atomically(path, &b)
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
    /// `n` little-endian values of `N` bytes each, decoded a slice at a time.
    fn array<T, const N: usize>(&mut self, n: usize, decode: fn([u8; N]) -> T) -> Option<Vec<T>> {
        let b = self.take(n.checked_mul(N)?)?;
        Some(
            b.chunks_exact(N)
                .map(|c| decode(c.try_into().expect("N bytes")))
                .collect(),
        )
    }
    fn f64s(&mut self, n: usize) -> Option<Vec<f64>> {
        self.array(n, f64::from_le_bytes)
    }
    fn u32s(&mut self, n: usize) -> Option<Vec<u32>> {
        self.array(n, u32::from_le_bytes)
    }
    fn f32s(&mut self, n: usize) -> Option<Vec<f32>> {
        self.array(n, f32::from_le_bytes)
    }
    fn bools(&mut self, n: usize) -> Option<Vec<bool>> {
        Some(self.take(n)?.iter().map(|&v| v != 0).collect())
    }
}

/// Reads a roadmap written for `key`.
pub fn load(path: &Path, key: u64) -> Result<Roadmap, CacheError> {
    let name = path.display().to_string();
    if !path.exists() {
        return Err(CacheError::Missing(name));
    }
    let bytes = std::fs::read(path).map_err(|reason| CacheError::Io {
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
    if checksum(body) != u64::from_le_bytes(tail.try_into().expect("8 bytes")) {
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
    let coordinates = r.f64s(6 * n).ok_or_else(short)?;
    let nodes: Vec<[f64; 6]> = coordinates
        .chunks_exact(6)
        .map(|c| c.try_into().expect("6 coordinates"))
        .collect();
    let node_clearance = r.f64s(n).ok_or_else(short)?;
    let node_clearance_lo = r.f64s(n).ok_or_else(short)?;
    let offsets = r.u32s(n + 1).ok_or_else(short)?;
    let neighbors = r.u32s(m).ok_or_else(short)?;
    let lengths = r.f32s(m).ok_or_else(short)?;
    let keep = r.bools(m / 2).ok_or_else(short)?;
    let lo = r.f64s(m / 2).ok_or_else(short)?;
    let hi = r.f64s(m / 2).ok_or_else(short)?;
    let edge_clearance = Brackets { lo, hi };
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
    Ok(Roadmap::from_parts(
        epsilon,
        threshold,
        RadiusGraph {
            nodes,
            offsets,
            neighbors,
            lengths,
            radius,
        },
        Brackets {
            lo: node_clearance_lo,
            hi: node_clearance,
        },
        edge_clearance,
        keep,
        crosses_output,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_roadmap() -> Roadmap {
        let nodes: Vec<[f64; 6]> = (0..5)
            .map(|i| [f64::from(i) * 0.5, 0.0, 1.0, 0.0, 1.0, 0.0])
            .collect();
        let graph = RadiusGraph::build(nodes, 0.75);
        let m = graph.n_edges();
        Roadmap::from_parts(
            0.1,
            0.3,
            graph,
            Brackets {
                lo: vec![0.4; 5],
                hi: vec![0.5; 5],
            },
            Brackets {
                lo: (0..m).map(|k| 0.1 * k as f64).collect(),
                hi: (0..m).map(|k| 0.2 * k as f64).collect(),
            },
            (0..m).map(|k| k % 2 == 0).collect(),
            (0..m).map(|k| k % 3 == 0).collect(),
        )
    }

    #[test]
    fn round_trip_and_rejections() {
        let dir = std::env::temp_dir().join(format!("fivebar-cache-{}", std::process::id()));
        let path = dir.join("r.bin");
        let r = sample_roadmap();
        save(&path, 42, &r).unwrap();
        let back = load(&path, 42).unwrap();
        assert_eq!(back.graph().nodes, r.graph().nodes);
        assert_eq!(back.graph().neighbors, r.graph().neighbors);
        assert_eq!(back.keep(), r.keep());
        assert_eq!(back.crosses_output(), r.crosses_output());
        assert_eq!(back.edge_clearance(), r.edge_clearance());
        assert_eq!(back.node_clearance(), r.node_clearance());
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
            let sum = checksum(&b[..end]);
            b[end..].copy_from_slice(&sum.to_le_bytes());
            b
        };
        let header = MAGIC.len() + 4 + 8 + 24;
        let n = r.graph().nodes.len();
        let offsets_at = header + 16 + n * 64;
        let mut bad = valid.clone();
        bad[offsets_at + 4..offsets_at + 8].copy_from_slice(&1000u32.to_le_bytes());
        std::fs::write(&path, resum(bad)).unwrap();
        let e = load(&path, 42).unwrap_err();
        assert!(e.to_string().contains("inconsistent graph"), "{e}");
        // An edge without its reverse (node 0's first neighbour moved to another node).
        let mut asym = valid.clone();
        let neighbors_at = offsets_at + 4 * (n + 1);
        let first = u32::from_le_bytes(valid[neighbors_at..neighbors_at + 4].try_into().unwrap());
        assert_eq!(first, 1, "node 0's first neighbour is node 1");
        asym[neighbors_at..neighbors_at + 4].copy_from_slice(&3u32.to_le_bytes());
        std::fs::write(&path, resum(asym)).unwrap();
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

/// The file of the roadmap of `design` built with `options` in `cache_dir`, and its key.
pub fn roadmap_file(design: &Design, options: &BuildOptions, cache_dir: &Path) -> (PathBuf, u64) {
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
            options.threshold_rule.key(),
        ],
    );
    let path = cache_dir.join(format!("{}-{key:016x}.roadmap", file_stem(design.name())));
    (path, key)
}

/// Saves a roadmap just built with `options` where [`load_or_build`] looks for it (what
/// `fivebar build` does, so that `plan`, `render` and `demo` reuse it).
pub fn save_built(
    design: &Design,
    options: &BuildOptions,
    cache_dir: &Path,
    roadmap: &Roadmap,
) -> std::io::Result<PathBuf> {
    let (path, key) = roadmap_file(design, options, cache_dir);
    save(&path, key, roadmap)?;
    Ok(path)
}

/// Load the roadmap of `design` with `options` from `cache_dir`, or build and save it.
/// A stale or corrupt file is rebuilt (the reason is in the provenance), never trusted.
/// `control` reports progress and can cancel the build.
pub fn load_or_build(
    design: &Design,
    options: &BuildOptions,
    cache_dir: &Path,
    progress: &mut (dyn FnMut(&str) + Send),
    control: &Control,
) -> Result<(Roadmap, Provenance), BuildError> {
    options.validate()?;
    let (path, key) = roadmap_file(design, options, cache_dir);
    let reason = match load(&path, key) {
        Ok(r) => return Ok((r, Provenance::Loaded(path))),
        Err(e) => e.to_string(),
    };
    progress(&format!("{reason}; building the roadmap"));
    let wfs = match options.epsilon {
        Some(_) => None,
        None => Some(load_or_estimate_wfs(
            design,
            &options.wfs_options(),
            cache_dir,
            progress,
        )?),
    };
    let (r, _) = build_roadmap_from(design, options, wfs, progress, control)?;
    match save(&path, key, &r) {
        Ok(()) => progress(&format!("saved the roadmap to {}", path.display())),
        Err(e) => progress(&format!(
            "could not save the roadmap to {}: {e}",
            path.display()
        )),
    }
    Ok((r, Provenance::Built { path, reason }))
}
