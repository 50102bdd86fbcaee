//! Output sinks. Every file is written atomically: to a temporary file beside it, then renamed,
//! so that an interrupted run never leaves a half-written file under the final name.
//!
//! Temporary files are named `.rotviz-<pid>-<random>.partial`: the prefix says they are ours
//! and the PID says whose, so a later run removes only those whose owner has died
//! ([`remove_stale_temporaries`]) and never another running render's, nor a user's file.

#![deny(missing_docs)]

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

pub mod animation;
mod format;
mod palette;
mod playback;
pub mod sequence;
mod shard;
mod video;

pub use format::{FORMATS, FileManifest, Format, format_list, sidecar_path};
pub use playback::{AnimationWriter, DEFAULT_QUALITY, Playback, find_ffmpeg};
pub use shard::{MAX_SHARDS, Shard};

/// Passes bytes on, counting them and hashing them (the sidecar's SHA-256 without reading
/// the file back).
pub struct HashingWriter<'a> {
    inner: &'a mut dyn Write,
    bytes: u64,
    hash: sha2::Sha256,
}

impl<'a> HashingWriter<'a> {
    /// Counts and hashes what is written to `inner`.
    pub fn new(inner: &'a mut dyn Write) -> Self {
        Self {
            inner,
            bytes: 0,
            hash: sha2::Sha256::default(),
        }
    }

    /// The bytes written and their SHA-256, in hex.
    pub fn finish(self) -> (u64, String) {
        use sha2::Digest;
        (self.bytes, sequence::hex(&self.hash.finalize()))
    }
}

impl Write for HashingWriter<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        use sha2::Digest;
        let n = self.inner.write(buf)?;
        self.hash.update(&buf[..n]);
        self.bytes += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

/// The prefix of every temporary file rotviz writes.
const TEMPORARY_PREFIX: &str = ".rotviz-";
const TEMPORARY_SUFFIX: &str = ".partial";

/// Writes `path` through `fill`, atomically: a temporary file in the same folder, flushed to
/// disk, renamed over `path`, and the folder synced so that the rename itself is durable.
///
/// Refuses to replace anything but a regular file (a device such as /dev/full, a FIFO, a
/// folder): those are not outputs, and replacing them would silently destroy them.
pub fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let mut file = AtomicFile::create(path)?;
    fill(&mut file)?;
    file.commit()
}

/// A file being written atomically: a temporary beside its final path until [`commit`];
/// dropped uncommitted, it leaves nothing behind.
///
/// [`commit`]: AtomicFile::commit
pub struct AtomicFile {
    path: PathBuf,
    out: BufWriter<tempfile::NamedTempFile>,
}

impl AtomicFile {
    /// Starts writing `path` (refusing to replace anything but a regular file).
    pub fn create(path: &Path) -> io::Result<Self> {
        check_replaceable(path)?;
        let prefix = format!("{TEMPORARY_PREFIX}{}-", std::process::id());
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(TEMPORARY_SUFFIX);
        // Outputs are ordinary files: readable as the umask allows, as `File::create` makes
        // them (tempfile's own default, 0600, is for secrets).
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(fs::Permissions::from_mode(0o666));
        }
        let folder = parent_dir(path);
        let temporary = builder.tempfile_in(folder).map_err(|e| {
            // tempfile names its random temporary; the user named the file and its folder.
            let text = e.to_string();
            let reason = text.split(" at path ").next().unwrap_or(&text);
            io::Error::new(
                e.kind(),
                format!(
                    "cannot create a file in {} ({reason}); rotviz writes a temporary file beside the output and renames it into place",
                    folder.display()
                ),
            )
        })?;
        Ok(Self {
            path: path.to_path_buf(),
            out: BufWriter::new(temporary),
        })
    }

    /// Flushes to disk and renames into place.
    pub fn commit(self) -> io::Result<()> {
        self.finish(true)
    }

    /// Renames into place without forcing the data to disk first: still atomic for readers
    /// and for a killed process, but after a power loss the file may be empty. For files whose
    /// readers check them (a sequence's frames, which resume verifies), and which are synced
    /// together at the end ([`sync_filesystem`]); two fsyncs per frame were 40 % of a 720p
    /// sequence's time on a 2-core machine.
    pub(crate) fn commit_unsynced(self) -> io::Result<()> {
        self.finish(false)
    }

    fn finish(self, sync: bool) -> io::Result<()> {
        let temporary = self.out.into_inner().map_err(|e| e.into_error())?;
        if sync {
            temporary.as_file().sync_all()?;
        }
        // A dropped NamedTempFile removes itself, so an error on the way leaves nothing.
        temporary.persist(&self.path).map_err(|e| e.error)?;
        if sync {
            sync_dir(parent_dir(&self.path));
        }
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.out.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// Forces what was written to the filesystem holding `dir` to disk: one `syncfs` on Linux;
/// elsewhere only the folder's entries are synced, and the files' data is left to the OS.
pub fn sync_filesystem(dir: &Path) {
    #[cfg(target_os = "linux")]
    if let Ok(folder) = fs::File::open(dir) {
        use std::os::fd::AsRawFd;
        // SAFETY: syncfs takes a file descriptor and nothing else; `folder` keeps it open.
        unsafe {
            libc::syncfs(folder.as_raw_fd());
        }
    }
    #[cfg(not(target_os = "linux"))]
    sync_dir(dir);
}

/// The folder a path is in (`.` for a bare file name).
fn parent_dir(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Errors unless `path` is absent or a regular file.
pub(crate) fn check_replaceable(path: &Path) -> io::Result<()> {
    match fs::symlink_metadata(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
        Ok(meta) if meta.is_file() => Ok(()),
        Ok(meta) => {
            let what = if meta.is_dir() {
                "a folder"
            } else if meta.file_type().is_symlink() {
                "a symbolic link"
            } else {
                "not a regular file (a device, FIFO or socket)"
            };
            Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{what}; rotviz replaces only regular files"),
            ))
        }
    }
}

/// Whether standard output was open when rotviz started. Rust's runtime opens /dev/null,
/// read-write, on a standard descriptor the parent left closed (`rotviz render --out - >&-`),
/// so a render written there would be lost with exit 0. A shell's `> /dev/null` opens it
/// write-only, which stays allowed.
pub fn stdout_is_open() -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let (Ok(null), Ok(out)) = (
            fs::metadata("/dev/null"),
            fs::metadata("/proc/self/fd/1").or_else(|_| fs::metadata("/dev/fd/1")),
        ) else {
            return true;
        };
        if out.rdev() != null.rdev() || out.dev() != null.dev() || out.ino() != null.ino() {
            return true;
        }
        // SAFETY: F_GETFL only reads the descriptor's flags (-1 if it is not open).
        let flags = unsafe { libc::fcntl(1, libc::F_GETFL) };
        flags != -1 && flags & libc::O_ACCMODE != libc::O_RDWR
    }
    #[cfg(not(unix))]
    {
        true
    }
}

/// Whether two paths name the same existing file (so an output would overwrite an input).
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (fs::canonicalize(a), fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Makes a rename in `dir` durable. Best effort: some file systems cannot sync a folder.
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
}

/// Removes rotviz temporaries in `dir` whose writing process is no longer alive (an earlier
/// run that was killed). Other files, and temporaries of live processes, are left alone.
pub fn remove_stale_temporaries(dir: &Path) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    let Ok(entries) = fs::read_dir(dir) else {
        return removed;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(owner) = temporary_owner(&name) else {
            continue;
        };
        if owner != std::process::id() && !process_alive(owner) {
            let path = entry.path();
            if fs::remove_file(&path).is_ok() {
                removed.push(path);
            }
        }
    }
    removed
}

/// The PID in a temporary's name `.rotviz-<pid>-<random>.partial`.
fn temporary_owner(name: &str) -> Option<u32> {
    let rest = name
        .strip_prefix(TEMPORARY_PREFIX)?
        .strip_suffix(TEMPORARY_SUFFIX)?;
    rest.split_once('-')?.0.parse().ok()
}

/// Whether a process with this PID exists. Where that cannot be told, it is assumed alive, so
/// that nothing is removed on a guess.
fn process_alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// An exclusive advisory lock on an output folder, held while a run writes into it. Two runs
/// into one folder would interleave their frames under one manifest.
#[derive(Debug)]
pub struct DirLock {
    _file: File,
}

/// Why an output folder could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    #[error(
        "{}: another rotviz run is writing into this folder; wait for it, or write somewhere else",
        .0.display()
    )]
    /// Another run holds the folder.
    Busy(PathBuf),
    #[error("{}: cannot lock the folder: {}", .0.display(), .1)]
    /// The folder's lock could not be taken or read.
    Io(PathBuf, io::Error),
}

impl DirLock {
    /// Locks the file `name` in `dir` (made if missing) without waiting: for runs that share a
    /// folder but must not run twice at once (the shards of a sequence).
    pub fn try_acquire_file(dir: &Path, name: &str) -> Result<Self, LockError> {
        let file = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(dir.join(name))
            .map_err(|e| LockError::Io(dir.into(), e))?;
        match file.try_lock() {
            Ok(()) => Ok(Self { _file: file }),
            Err(std::fs::TryLockError::WouldBlock) => Err(LockError::Busy(dir.into())),
            Err(std::fs::TryLockError::Error(e)) => Err(LockError::Io(dir.into(), e)),
        }
    }

    /// Locks `dir` (which must exist) without waiting. On Unix the folder itself is locked (no
    /// lock file, so a read-only folder can still be checked); elsewhere `dir/.rotviz.lock`.
    pub fn try_acquire(dir: &Path) -> Result<Self, LockError> {
        let file = if cfg!(unix) {
            File::open(dir)
        } else {
            File::options()
                .create(true)
                .truncate(false)
                .write(true)
                .open(dir.join(".rotviz.lock"))
        }
        .map_err(|e| LockError::Io(dir.into(), e))?;
        match file.try_lock() {
            Ok(()) => Ok(Self { _file: file }),
            Err(fs::TryLockError::WouldBlock) => Err(LockError::Busy(dir.into())),
            Err(fs::TryLockError::Error(e)) => Err(LockError::Io(dir.into(), e)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("rotviz-output-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn temporaries_carry_their_owner() {
        assert_eq!(temporary_owner(".rotviz-1234-abcDEF.partial"), Some(1234));
        assert_eq!(temporary_owner(".notes.partial"), None);
        assert_eq!(temporary_owner(".frame_00001.png.99.partial"), None);
        assert_eq!(temporary_owner(".rotviz-x-abc.partial"), None);
    }

    #[test]
    fn only_dead_owners_temporaries_are_removed() {
        let dir = scratch("stale");
        // PID 1 is alive on Linux; a PID beyond pid_max never is.
        let live = dir.join(".rotviz-1-aaaaaa.partial");
        let dead = dir.join(".rotviz-4294967295-bbbbbb.partial");
        let users = dir.join(".notes.partial");
        let mine = dir.join(format!(".rotviz-{}-cccccc.partial", std::process::id()));
        for p in [&live, &dead, &users, &mine] {
            fs::write(p, b"x").unwrap();
        }
        let removed = remove_stale_temporaries(&dir);
        assert_eq!(removed, vec![dead.clone()]);
        assert!(live.exists() && users.exists() && mine.exists() && !dead.exists());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn atomic_writes_leave_no_temporary_and_refuse_special_files() {
        let dir = scratch("atomic");
        let path = dir.join("a.txt");
        write_atomically(&path, |w| w.write_all(b"one")).unwrap();
        write_atomically(&path, |w| w.write_all(b"two")).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"two");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let plain = dir.join("plain.txt");
            File::create(&plain).unwrap();
            let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode();
            assert_eq!(
                mode(&path),
                mode(&plain),
                "outputs get the umask's permissions"
            );
            fs::remove_file(&plain).unwrap();
        }
        // A failing writer leaves the old file and no temporary.
        let err = write_atomically(&path, |_| Err(io::Error::other("boom"))).unwrap_err();
        assert_eq!(err.to_string(), "boom");
        assert_eq!(fs::read(&path).unwrap(), b"two");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        // A folder is not replaced.
        let sub = dir.join("sub");
        fs::create_dir(&sub).unwrap();
        assert!(write_atomically(&sub, |w| w.write_all(b"x")).is_err());
        assert!(sub.is_dir());
        #[cfg(unix)]
        {
            let err = write_atomically(Path::new("/dev/null"), |w| w.write_all(b"x")).unwrap_err();
            assert!(err.to_string().contains("not a regular file"), "{err}");
        }
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_locked_folder_is_busy() {
        let dir = scratch("lock");
        let held = DirLock::try_acquire(&dir).unwrap();
        assert!(matches!(
            DirLock::try_acquire(&dir),
            Err(LockError::Busy(_))
        ));
        drop(held);
        DirLock::try_acquire(&dir).unwrap();
        fs::remove_dir_all(&dir).unwrap();
    }
}
