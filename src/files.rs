//! Reading the files a user names (scenario, meshes, checkpoints) or that a
//! run directory holds (`scenario.toml`, `series.csv`, `summary.json`,
//! frames): only a regular file is read, and at most what a valid file of
//! its kind can hold, so that a FIFO, a device, a directory or a socket in
//! their place is refused at once instead of hanging the command or
//! filling the memory (`/dev/zero`).
//!
//! Errors are [`io::Error`]s whose text names the kind of file found or
//! its size and the cap, without the path: callers put the path first.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// Largest scenario file read (bytes): a scenario is a few kB; 16 MiB
/// leaves room for generated ones with long lists.
pub const SCENARIO_CAP: u64 = 16 << 20;
/// Largest mesh file read (bytes): a binary STL of 2 GiB holds about 43
/// million triangles, more than a run's memory estimate leaves room for.
pub const MESH_CAP: u64 = 2 << 30;
/// Largest `summary.json` read (bytes): the resolved scenario (at most
/// [`SCENARIO_CAP`]) as JSON and a few numbers.
pub const SUMMARY_CAP: u64 = 64 << 20;
/// Largest `series.csv` or `.pvd` index read whole by `scree analyze`
/// (bytes): 4 GiB of rows is about 250 million numbers, 2 GB of memory.
pub const TABLE_CAP: u64 = 4 << 30;
/// Largest particle frame read (bytes): a frame takes about 150 bytes a
/// particle, so 64 GiB is some 400 million particles.
pub const FRAME_CAP: u64 = 64 << 30;

/// What `meta`'s file is, for a message: `a FIFO (named pipe)`, `a directory`.
fn kind(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        match () {
            _ if t.is_fifo() => return "a FIFO (named pipe)",
            _ if t.is_socket() => return "a socket",
            _ if t.is_block_device() => return "a block device",
            _ if t.is_char_device() => return "a character device",
            _ => {}
        }
    }
    match () {
        _ if t.is_dir() => "a directory",
        _ if t.is_symlink() => "a symbolic link",
        _ => "not a plain file",
    }
}

fn not_regular(meta: &std::fs::Metadata) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("it is {}, not a regular file", kind(meta)),
    )
}

fn too_large(len: u64, cap: u64) -> io::Error {
    let most = match cap {
        _ if cap >= 1 << 30 && cap.is_multiple_of(1 << 30) => format!("{} GiB", cap >> 30),
        _ if cap >= 1 << 20 && cap.is_multiple_of(1 << 20) => format!("{} MiB", cap >> 20),
        _ => format!("{cap} bytes"),
    };
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!("it holds {len} bytes, more than the {most} a valid file of its kind can hold"),
    )
}

/// Opens `path` for reading if it is a regular file, and its size (bytes).
/// The path is looked at first and the opened handle again, so that a
/// FIFO put in its place meanwhile is refused too; the open does not
/// block on one (`O_NONBLOCK`, which a regular file ignores).
pub fn open(path: &Path) -> io::Result<(File, u64)> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    Ok((file, meta.len()))
}

/// The bytes of the regular file `path`, refused if it holds more than
/// `cap` bytes (or grows past it while being read).
pub fn read(path: &Path, cap: u64) -> io::Result<Vec<u8>> {
    let (file, len) = open(path)?;
    if len > cap {
        return Err(too_large(len, cap));
    }
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(cap.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(too_large(bytes.len() as u64, cap));
    }
    Ok(bytes)
}

/// [`read`] as UTF-8 text.
pub fn read_text(path: &Path, cap: u64) -> io::Result<String> {
    String::from_utf8(read(path, cap)?).map_err(|_| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A FIFO, a directory and a character device are refused by kind
    /// without blocking; a file over the cap by size; a file at the cap
    /// is read whole.
    #[test]
    fn only_regular_files_within_the_cap_are_read() {
        let dir = crate::output::test_dir("files");
        let fifo = dir.join("pipe");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: a NUL-terminated path
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        for (p, what) in [
            (fifo.as_path(), "a FIFO (named pipe)"),
            (dir.as_path(), "a directory"),
            (Path::new("/dev/zero"), "a character device"),
        ] {
            let e = read(p, 100).unwrap_err().to_string();
            assert_eq!(e, format!("it is {what}, not a regular file"), "{p:?}");
        }
        let f = dir.join("f");
        std::fs::write(&f, b"0123456789").unwrap();
        assert_eq!(read(&f, 10).unwrap(), b"0123456789");
        let e = read(&f, 9).unwrap_err().to_string();
        assert!(e.contains("holds 10 bytes, more than the 9 bytes"), "{e}");
        std::fs::write(&f, [0xff, 0xfe]).unwrap();
        assert!(read_text(&f, 10).is_err());
    }
}
