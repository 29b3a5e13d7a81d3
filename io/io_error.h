// The typed error of io/: every failure to read or write a file names the file and the cause.
#pragma once

#include <stdexcept>
#include <string>

namespace ealio::io {

enum class IoErrorCode {
  kFileMissing,   // the file does not exist or cannot be opened
  kNotABag,       // no ROS bag header
  kBadVersion,    // a bag version other than 2.0
  kTruncated,     // the file ends inside a record
  kCorrupt,       // a record or chunk cannot be decoded
  kTopicMissing,  // a configured topic is not in the bag
  kWrongType,     // a topic has another message type than configured
  kBadMessage,    // a message's content is inconsistent (fields, sizes)
  kWriteFailed,   // a file could not be written
  kBadFormat,     // a text file (trajectory) does not parse
};

// Returns a short stable name for an error code ("truncated", "topic-missing", ...).
const char* ToString(IoErrorCode code);

class IoError : public std::runtime_error {
 public:
  IoError(IoErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  IoErrorCode code() const { return code_; }

 private:
  IoErrorCode code_;
};

}  // namespace ealio::io
