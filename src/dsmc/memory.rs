//! What a DSMC run needs in memory, and what the machine has: a run that does not fit is
//! refused before it allocates (an allocation that fails aborts the process, and from Python
//! the interpreter with it).
//!
//! The machine's side is read where Linux states it: `MemAvailable` of `/proc/meminfo`, the
//! cgroup's `memory.max` less its `memory.current`, and the process's address-space limit in
//! `/proc/self/limits` (`ulimit -v`); the smallest counts. Elsewhere nothing is known and
//! nothing is refused. Written here because the crates that ask the system (`sysinfo`) read
//! neither the cgroup nor the limit.

use crate::error::ParameterError;

/// Bytes of a particle in `d` dimensions: its velocity and its speed.
pub(crate) fn particle_bytes(d: usize) -> u64 {
    8 * (d as u64 + 1)
}

/// The bytes a run of `particles` per replica needs with `concurrent` replicas at once: the
/// particles, and a margin of an eighth for the blocks, the histogram and the allocator.
pub(crate) fn run_bytes(d: usize, particles: usize, concurrent: usize) -> u64 {
    let bytes = particle_bytes(d) * particles as u64 * concurrent as u64;
    bytes + bytes / 8
}

/// The bytes this process can still have, where the system says (see the module doc).
pub(crate) fn available_bytes() -> Option<u64> {
    let kib = |text: &str, key: &str| -> Option<u64> {
        let line = text.lines().find(|l| l.starts_with(key))?;
        line[key.len()..]
            .trim()
            .trim_end_matches("kB")
            .trim()
            .parse::<u64>()
            .ok()
            .map(|k| k * 1024)
    };
    let meminfo = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| kib(&t, "MemAvailable:"));
    let read_number = |path: &str| -> Option<u64> {
        std::fs::read_to_string(path)
            .ok()?
            .trim()
            .parse::<u64>()
            .ok()
    };
    let cgroup = read_number("/sys/fs/cgroup/memory.max")
        .map(|max| max.saturating_sub(read_number("/sys/fs/cgroup/memory.current").unwrap_or(0)));
    let address_space = std::fs::read_to_string("/proc/self/limits")
        .ok()
        .and_then(|t| {
            let line = t.lines().find(|l| l.starts_with("Max address space"))?;
            // soft limit, in bytes, or "unlimited"
            line.split_whitespace().nth(3)?.parse::<u64>().ok()
        });
    [meminfo, cgroup, address_space].into_iter().flatten().min()
}

/// Refuse a run of `needed` bytes where only `available` are to be had.
pub(crate) fn check(
    needed: u64,
    available: Option<u64>,
    describe: impl FnOnce() -> String,
) -> Result<(), ParameterError> {
    match available {
        Some(available) if needed > available => Err(ParameterError::new(
            "particles",
            format!(
                "{} needs about {:.2} GB of memory and {:.2} GB are available: fewer particles or replicas",
                describe(),
                needed as f64 / 1e9,
                available as f64 / 1e9
            ),
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The run the scan aborted on: d = 16, 5e7 particles, 64 replicas (2 at once here) is
    /// 13.6 GB of particles; refused under 8 GB, accepted under 16 GB.
    #[test]
    fn a_run_larger_than_the_memory_is_refused() {
        let needed = run_bytes(16, 50_000_000, 2);
        assert_eq!(particle_bytes(16) * 50_000_000, 6_800_000_000);
        assert!(needed > 13_600_000_000 && needed < 16_000_000_000);
        let err = check(needed, Some(8_000_000_000), || "this run".into()).unwrap_err();
        assert_eq!(err.parameter, "particles");
        assert!(
            err.message.contains("15.30 GB") && err.message.contains("8.00 GB"),
            "{err}"
        );
        assert!(check(needed, Some(16_000_000_000), String::new).is_ok());
        assert!(check(needed, None, String::new).is_ok());
    }

    #[test]
    fn the_machine_says_what_it_has() {
        if std::path::Path::new("/proc/meminfo").exists() {
            let bytes = available_bytes().expect("Linux states MemAvailable");
            assert!(bytes > 1 << 20, "{bytes}");
        }
    }
}
