//! What the command-line tests share.

use std::path::{Path, PathBuf};

/// A fresh folder under the system's temporary one for a test's files,
/// `ssdo-KIND-NAME-PID`, as a canonical path (what the programs under test
/// resolve relative paths against). It is removed with everything in it when the test
/// ends, unless the test failed: a failed test's files stay for a look.
pub struct TestDir(PathBuf);

impl TestDir {
    pub fn new(kind: &str, name: &str) -> TestDir {
        let d = std::env::temp_dir().join(format!("ssdo-{kind}-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TestDir(std::fs::canonicalize(&d).unwrap())
    }
}

impl std::ops::Deref for TestDir {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for TestDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TestDir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}
