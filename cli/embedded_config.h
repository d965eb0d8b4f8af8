// The default study, embedded at build time from configs/ so that `perch` with no arguments runs
// without any file at hand.
#pragma once

namespace perch {

extern const char* const kEmbeddedDefaultStudyName;  // the file it came from
extern const char* const kEmbeddedDefaultStudy;      // its YAML text

}  // namespace perch
