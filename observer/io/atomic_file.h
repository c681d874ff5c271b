// Reading and writing whole files at the boundary. Writes are atomic: the text goes to a temporary
// file in the same directory, is flushed to disk, and replaces the target by rename(2), so a reader
// never sees a half-written file and a failed write leaves the old file untouched.
#ifndef WG2_OBSERVER_IO_ATOMIC_FILE_H_
#define WG2_OBSERVER_IO_ATOMIC_FILE_H_

#include <string>
#include <string_view>

namespace wg2 {

// Throws InputError (file, reason) when the file cannot be read or is a directory.
std::string ReadTextFile(const std::string& path);

// Throws InputError (file, reason) when the file cannot be written; the target is then unchanged.
void WriteFileAtomically(const std::string& path, std::string_view contents);

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_ATOMIC_FILE_H_
