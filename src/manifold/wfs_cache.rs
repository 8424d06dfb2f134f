//! The wfs estimate W of each design, cached as JSON beside the roadmaps
//! (`DESIGN-KEY.wfs.json`, keyed by the design's dimensions, the seed, the search's stop rule
//! and round limit, and [`WFS_VERSION`]). W depends on nothing else, so every roadmap of the
//! design with ε derived from W shares it. An unreadable or mismatched file is searched
//! again, never trusted.

use std::path::{Path, PathBuf};

use super::wfs::{WfsError, WfsEstimate, WfsOptions, estimate_wfs};
use crate::model::Design;
use crate::store::{file_stem, key_of, write_atomically};

/// Version of the wfs files; bump when the bottleneck search changes what it finds.
pub const WFS_VERSION: u32 = 6;

/// The file that holds (or will hold) the estimate of `design` searched with `options`.
pub fn wfs_file(design: &Design, options: &WfsOptions, cache_dir: &Path) -> PathBuf {
    let mut numbers = design.params().to_array().to_vec();
    numbers.extend([
        options.seed as f64,
        options.stop.key(),
        options.max_rounds as f64,
    ]);
    let key = key_of(&numbers, WFS_VERSION);
    cache_dir.join(format!("{}-{key:016x}.wfs.json", file_stem(design.name())))
}

/// The wfs estimate of `design` with `options` from `cache_dir`, or searched and saved there;
/// `progress` receives one line per search round and one for the file.
pub fn load_or_estimate_wfs(
    design: &Design,
    options: &WfsOptions,
    cache_dir: &Path,
    progress: &mut (dyn FnMut(&str) + Send),
) -> Result<WfsEstimate, WfsError> {
    let path = wfs_file(design, options, cache_dir);
    if let Ok(text) = std::fs::read_to_string(&path)
        && let Ok(est) = serde_json::from_str::<WfsEstimate>(&text)
    {
        progress(&format!("loaded W = {:?} from {}", est.w, path.display()));
        return Ok(est);
    }
    let est = estimate_wfs(design, options, &mut |e| progress(&e.round_line()))?;
    let saved = std::fs::create_dir_all(cache_dir).and_then(|()| {
        let json = serde_json::to_string(&est).map_err(std::io::Error::other)?;
        write_atomically(&path, json.as_bytes())
    });
    match saved {
        Ok(()) => progress(&format!("saved W to {}", path.display())),
        Err(e) => progress(&format!("could not save W to {}: {e}", path.display())),
    }
    Ok(est)
}
