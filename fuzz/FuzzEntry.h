/// \file FuzzEntry.h
/// \brief The fuzzed entry points (scene parser, plan reader, mesh loader, problem setup of an
/// edited scene) and what counts as a correct answer to any input: the libFuzzer targets and the
/// regression replay (a ctest test) call the same functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace gbt::fuzz
{
/// \brief parseScene() on \a data as YAML text. Correct: a SceneError naming the scene and the key,
/// or a scene whose numbers are finite, whose bounds are ordered and whose system validates.
/// \return "" if the answer was correct, else what was wrong.
std::string checkScene(const std::uint8_t *data, std::size_t size);

/// \brief planFromJson() on \a data. Correct: a std::runtime_error starting "plan file:", or a
/// plan that writes back (planToJson) to a text that reads back to the same text.
/// \return "" if the answer was correct, else what was wrong.
std::string checkPlan(const std::uint8_t *data, std::size_t size);

/// \brief loadMesh() on data[1..] written to a file whose extension data[0] selects (obj, stl,
/// ply, dae, gltf, glb; see meshExtension()). Correct: a MeshError naming the file, or a mesh
/// with triangles, finite vertices and in-range indices.
/// \return "" if the answer was correct, else what was wrong.
std::string checkMesh(const std::uint8_t *data, std::size_t size);

/// \brief Edits of examples/scenes/env3_block.yaml as the Python module makes them (records of a
/// field byte, a value byte selecting an extreme number such as 1e308, 1e-300, inf or NaN, or the
/// 8 bytes of a raw double), then io::problemDescription(), planning::BeliefProblem and a solve of
/// 20 iterations. Correct: a planning::SetupError or io::SceneError naming a key and a reason, the
/// documented refusal of a planning time that is not a number, or a plan.
/// \return "" if the answer was correct, else what was wrong.
std::string checkProblem(const std::uint8_t *data, std::size_t size);

/// \brief The answer "\a e escaped": an exception of a type the entry point does not document.
inline std::string unexpected(const std::exception &e)
{
    return std::string("unexpected exception: ") + e.what();
}

/// \brief The file extension (with the dot) that a mesh input's first byte \a selector selects.
std::string meshExtension(std::uint8_t selector);
} // namespace gbt::fuzz
