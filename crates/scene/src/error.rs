use std::path::PathBuf;

/// Everything that can go wrong while building a scene. Each variant prints as
/// one line that names the file and the problem.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: {message}")]
    Invalid { path: PathBuf, message: String },
    #[error("{path}: {message}")]
    TooLarge { path: PathBuf, message: String },
    #[error("unknown built-in scene '{name}' (known: {known})")]
    UnknownBuiltin { name: String, known: String },
    #[error(
        "{0}: not a scene (expected a .toml scene file, a mesh {meshes}, or a built-in name)",
        meshes = crate::loaders::mesh_extensions_text()
    )]
    UnsupportedSceneKind(PathBuf),
}

impl SceneError {
    pub fn parse(path: impl Into<PathBuf>, message: impl std::fmt::Display) -> Self {
        SceneError::Parse {
            path: path.into(),
            message: message.to_string(),
        }
    }
    pub fn invalid(path: impl Into<PathBuf>, message: impl std::fmt::Display) -> Self {
        SceneError::Invalid {
            path: path.into(),
            message: message.to_string(),
        }
    }
    pub fn too_large(path: impl Into<PathBuf>, message: impl std::fmt::Display) -> Self {
        SceneError::TooLarge {
            path: path.into(),
            message: message.to_string(),
        }
    }
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        SceneError::Io {
            path: path.into(),
            source,
        }
    }
}
