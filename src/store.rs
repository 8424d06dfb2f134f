//! Small helpers shared by the files every layer caches (the roadmap files, the W files, the
//! design studies' result files): atomic writes and the FNV-1a hash that keys and checksums
//! them.

use std::io::Write;
use std::path::Path;

/// 64-bit FNV-1a of `bytes` (keys and checksums; not cryptographic).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Writes `bytes` to a temporary file beside `path` named for this process and call, then
/// renames it over `path`: a crash never leaves a half file in place, and two writers (the
/// app and the CLI, two builds, two array tasks) never share a temporary file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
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

/// The checksum of a cache file's body: FNV-1a's xor-and-multiply step on its 8-byte
/// little-endian words (the last, short one zero-padded) and then on the length, so that
/// truncation and a flipped bit anywhere change it. Not cryptographic: it catches damage, not
/// forgery. Eight times fewer steps than byte-wise FNV-1a.
pub fn checksum(bytes: &[u8]) -> u64 {
    const PRIME: u64 = 0x0100_0000_01b3;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut words = bytes.chunks_exact(8);
    for w in &mut words {
        h = (h ^ u64::from_le_bytes(w.try_into().expect("8 bytes"))).wrapping_mul(PRIME);
        h ^= h >> 31;
    }
    let rest = words.remainder();
    if !rest.is_empty() {
        let mut last = [0u8; 8];
        last[..rest.len()].copy_from_slice(rest);
        h = (h ^ u64::from_le_bytes(last)).wrapping_mul(PRIME);
        h ^= h >> 31;
    }
    (h ^ bytes.len() as u64).wrapping_mul(PRIME)
}

/// The key of a cached result: a hash of every number it depends on, the format `version` of
/// its file, and the package version (a new release may compute differently with the same
/// settings: its files are never reused).
pub fn key_of(numbers: &[f64], version: u32) -> u64 {
    let mut bytes = Vec::new();
    for v in numbers {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    bytes.extend_from_slice(&version.to_le_bytes());
    bytes.extend_from_slice(env!("CARGO_PKG_VERSION").as_bytes());
    fnv1a(&bytes)
}

/// A file name made from a design's name: path separators and spaces replaced by `_`.
pub fn file_stem(name: &str) -> String {
    name.replace(['/', ' ', '\\'], "_")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_known_values() {
        // The published FNV-1a 64-bit test vectors.
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn the_checksum_sees_every_bit_and_the_length() {
        let base: Vec<u8> = (0..37u8).collect();
        let h = checksum(&base);
        for i in 0..base.len() {
            for bit in 0..8 {
                let mut b = base.clone();
                b[i] ^= 1 << bit;
                assert_ne!(checksum(&b), h, "byte {i} bit {bit}");
            }
        }
        let mut longer = base.clone();
        longer.push(0);
        assert_ne!(checksum(&longer), h, "a zero byte appended");
        assert_ne!(checksum(&base[..36]), h, "truncated");
    }

    #[test]
    fn atomic_write_leaves_no_temporary_file() {
        let dir = std::env::temp_dir().join(format!("fivebar-store-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("x.bin");
        write_atomically(&path, b"one").unwrap();
        write_atomically(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
