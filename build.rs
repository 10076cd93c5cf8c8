//! Compiles every `shaders/*.comp` to SPIR-V in OUT_DIR with shaderc. `#include "x.glsl"`
//! resolves against `shaders/common/`. A GLSL error fails the build with the compiler's message.

use std::path::{Path, PathBuf};

fn main() {
    let shader_dir = Path::new("shaders");
    let common_dir = shader_dir.join("common");
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    println!("cargo:rerun-if-changed=shaders");
    let compiler = shaderc::Compiler::new().expect("shaderc compiler could not be created");
    let mut sources: Vec<PathBuf> = std::fs::read_dir(shader_dir)
        .expect("shaders/ directory is missing")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    sources.sort();
    if let Ok(entries) = std::fs::read_dir(&common_dir) {
        for entry in entries.flatten() {
            println!("cargo:rerun-if-changed={}", entry.path().display());
        }
    }
    let mut failed = false;
    for path in sources
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "comp"))
    {
        println!("cargo:rerun-if-changed={}", path.display());
        let source = std::fs::read_to_string(path).expect("shader source is unreadable");
        let mut options = shaderc::CompileOptions::new().expect("shaderc options");
        options.set_target_env(
            shaderc::TargetEnv::Vulkan,
            shaderc::EnvVersion::Vulkan1_2 as u32,
        );
        options.set_optimization_level(shaderc::OptimizationLevel::Performance);
        let common = common_dir.clone();
        options.set_include_callback(move |name, _kind, _from, _depth| {
            let file = common.join(name);
            std::fs::read_to_string(&file)
                .map(|content| shaderc::ResolvedInclude {
                    resolved_name: file.display().to_string(),
                    content,
                })
                .map_err(|e| format!("cannot include {}: {e}", file.display()))
        });
        let name = path.display().to_string();
        match compiler.compile_into_spirv(
            &source,
            shaderc::ShaderKind::Compute,
            &name,
            "main",
            Some(&options),
        ) {
            Ok(artifact) => {
                let stem = path.file_stem().expect("shader has a name");
                let out = out_dir.join(format!("{}.spv", stem.to_string_lossy()));
                std::fs::write(out, artifact.as_binary_u8()).expect("cannot write SPIR-V");
            }
            Err(e) => {
                eprintln!("{e}");
                println!("cargo:warning=shader {name} failed to compile: {e}");
                failed = true;
            }
        }
    }
    if failed {
        panic!("GLSL compilation failed; see the messages above");
    }
}
