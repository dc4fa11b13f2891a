# Post-processes one fastddsgen <Type>PubSubTypes.cxx (run by idl/CMakeLists.txt after every
# generation): its deserialize() catches only NotEnoughMemoryException, so a malformed sample whose
# bytes make Fast CDR throw BadParamException (a boolean byte other than 0/1, a non-zero first
# encapsulation byte; found by tests/fuzz) escapes from DataReader::take_next_sample - Fast DDS 2.9
# calls deserialize() without a try and ignores its result - and ends the receiving process. After
# the patch every Fast CDR exception is caught and the sample is reset to a default-constructed
# message, which every converter refuses with a reason (docs/reliability.md, "Fuzzing").
# Usage: cmake -DFILE=<...>PubSubTypes.cxx -DTYPE=<Type> -P patch_type_support.cmake
file(READ "${FILE}" text)
set(from
"                p_type->deserialize(deser);
            }
            catch (eprosima::fastcdr::exception::NotEnoughMemoryException& /*exception*/)
            {
                return false;
            }")
set(to
"                p_type->deserialize(deser);
            }
            catch (eprosima::fastcdr::exception::Exception& /*exception*/)
            {
                // rdogm (idl/patch_type_support.cmake): any malformed sample, not only a short one,
                // becomes a default message instead of an exception out of DataReader::take.
                *static_cast<${TYPE}*>(data) = ${TYPE}();
                return false;
            }")
string(FIND "${text}" "${from}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "patch_type_support: the deserialize() pattern is not in ${FILE} "
                      "(fastddsgen template changed?)")
endif()
string(REPLACE "${from}" "${to}" text "${text}")
file(WRITE "${FILE}" "${text}")
