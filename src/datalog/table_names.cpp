#include "table_names.h"

namespace cramq::datalog {

std::string key_identifier(const std::string& key) {
  std::string s;
  for (char c : key) {
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))
      s += c;
    else if (c == '_')
      s += "__";
    else if (c == '+')
      s += "_plus";
    else if (c == '/')
      s += "_";
    else if (c == '$')
      s += "q_";
  }
  return s;
}

std::string csv_table_name(const std::string& key) {
  return "cramq_csv_" + key_identifier(key);
}

}  // namespace cramq::datalog
