#include "io/io_error.h"

namespace ealio::io {

const char* ToString(IoErrorCode code) {
  switch (code) {
    case IoErrorCode::kFileMissing:
      return "file-missing";
    case IoErrorCode::kNotABag:
      return "not-a-bag";
    case IoErrorCode::kBadVersion:
      return "bad-version";
    case IoErrorCode::kTruncated:
      return "truncated";
    case IoErrorCode::kCorrupt:
      return "corrupt";
    case IoErrorCode::kTopicMissing:
      return "topic-missing";
    case IoErrorCode::kWrongType:
      return "wrong-type";
    case IoErrorCode::kBadMessage:
      return "bad-message";
    case IoErrorCode::kWriteFailed:
      return "write-failed";
    case IoErrorCode::kBadFormat:
      return "bad-format";
  }
  return "unknown";
}

}  // namespace ealio::io
