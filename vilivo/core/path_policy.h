// The path policy: what a user's file may name as a path.
//
//  - A name that becomes one component of an output path (a rig's camera, a scenario, a run, a
//    results folder) is a safe file name: 1 to 128 characters of letters, digits and "_.+-", not
//    starting with "." or "-". So "../x", "..", "a/b", "" and names with spaces or control
//    characters are refused, and no output lands outside the folder the user named with -o.
//  - A file that a scene refers to (a glTF buffer or image URI) lies inside the scene's own folder,
//    symbolic links resolved: a scene is a folder that can be copied and shared, and reading
//    beside it would make its renders depend on files that do not travel with it.
// Both throw InputError naming the file, the field and the name.
#pragma once

#include <string>

namespace vilivo {

bool isSafePathComponent(const std::string& name);

// Throws InputError(where, field, ...) unless `name` is a safe path component.
void checkPathComponent(const std::string& name, const std::string& where, const std::string& field);

// True when `path` (relative paths from the working directory; symbolic links resolved as far
// as the path exists) lies inside `folder`, or is it.
bool isInsideFolder(const std::string& path, const std::string& folder);

// True when a and b name the same file (the same inode where both exist, else the same path once
// made absolute and normalised): an output that would replace an input.
bool isSameFile(const std::string& a, const std::string& b);

}  // namespace vilivo
