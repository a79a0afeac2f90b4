/// \file
/// Text made safe for a terminal: what dlap prints may hold a file name or a header's bytes,
/// whose escape sequences would drive the user's terminal.
#ifndef DLAP_SUPPORT_PRINTABLE_H
#define DLAP_SUPPORT_PRINTABLE_H

#include <string>

namespace dlap {

/// `text` with its control characters (other than line breaks and tabs) and DEL shown as
/// backslash, x and two hexadecimal digits. Other bytes, UTF-8 included, are kept.
std::string printable_text(const std::string& text);

}  // namespace dlap

#endif
