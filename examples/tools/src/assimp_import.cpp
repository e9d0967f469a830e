#include "assimp_import.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <limits>

#include "kdpack/error.hpp"
#include "polygon.hpp"

namespace kdpack::tools::detail {

namespace {

// No post-processing during the import itself: Debian builds assimp with ai_assert enabled,
// and aiProcess_Triangulate asserts (aborting the process) on the inconsistent meshes that
// truncated files produce. Instead assimp's validation step runs on its own afterwards (it
// reports errors instead of asserting) and append_fan() splits polygons. No
// JoinIdenticalVertices: vertex and triangle order stay as in the file.
constexpr unsigned kImportFlags = 0;

void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, Mesh& out,
                 const std::string& what) {
    const aiMatrix4x4 transform = parent * node.mTransformation;
    const bool identity = transform.IsIdentity();
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
        if (node.mMeshes[m] >= scene.mNumMeshes)
            throw Error(ErrorCode::io, what + ": node refers to a missing mesh");
        const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
        const std::size_t base = out.positions.size() / 3;
        const std::size_t first_index = out.indices.size();
        if (base + mesh.mNumVertices > std::numeric_limits<std::uint32_t>::max())
            throw Error(ErrorCode::io, what + ": more than 2^32 vertices");
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const aiVector3D p = identity ? mesh.mVertices[v] : transform * mesh.mVertices[v];
            out.positions.insert(out.positions.end(), {p.x, p.y, p.z});
        }
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            append_fan<unsigned>(out.indices, {face.mIndices, face.mNumIndices}, mesh.mNumVertices,
                                 what);
        }
        // append_fan checked the indices against this mesh; now make them global.
        for (std::size_t i = first_index; i < out.indices.size(); ++i)
            out.indices[i] += static_cast<std::uint32_t>(base);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
        append_node(scene, *node.mChildren[c], transform, out, what);
}

Mesh flatten(const aiScene* imported, Assimp::Importer& importer, const std::string& what) {
    if (imported == nullptr) throw Error(ErrorCode::io, what + ": " + importer.GetErrorString());
    const aiScene* scene = importer.ApplyPostProcessing(aiProcess_ValidateDataStructure);
    if (scene == nullptr)
        throw Error(ErrorCode::io, what + ": invalid data: " + importer.GetErrorString());
    if (scene->mRootNode == nullptr || scene->mNumMeshes == 0)
        throw Error(ErrorCode::io, what + ": no meshes in file");
    Mesh mesh;
    append_node(*scene, *scene->mRootNode, aiMatrix4x4{}, mesh, what);
    return mesh;
}

} // namespace

Mesh assimp_import_file(const std::filesystem::path& path, const std::string& what) {
    Assimp::Importer importer;
    return flatten(importer.ReadFile(path.string(), kImportFlags), importer, what);
}

Mesh assimp_import_memory(std::span<const unsigned char> bytes, const std::string& hint,
                          const std::string& what) {
    Assimp::Importer importer;
    return flatten(
        importer.ReadFileFromMemory(bytes.data(), bytes.size(), kImportFlags, hint.c_str()),
        importer, what);
}

} // namespace kdpack::tools::detail
