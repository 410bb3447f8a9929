"""libFAUDES' IsIndicatorEventDiagnosable(G, FailureTypeMap, std::string&) for the tests.

The `faudes` binding exposes only the two-argument overload, which calls IsEventDiagnosable and so ignores
the indicator events (diag_eventdiagnosis.cpp); the three-argument function holds the indicator test and is
exported by the binding's shared library, so it is called through ctypes with a libstdc++ std::string
(pointer, length, 16-byte local buffer) for the report. The failure type map is read from the token form
libFAUDES writes, with an <IndicatorEvents> section the binding cannot set.
"""
import ctypes

SYMBOL = ("_ZN6faudes27IsIndicatorEventDiagnosableERKNS_11TcGeneratorINS_8AttrTypeES1_NS_15AttributeCFlagsES1_EERK"
          "NS_23AttributeFailureTypeMapERNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEE")


def failure_type_map(path, faults, indicators):
    """A FailureTypeMap with one failure type 'F' holding ``faults`` and its ``indicators``."""
    import faudes

    with open(path, "w") as fh:
        fh.write("<FailureTypes>\nF\n<FailureEvents>\n" + "\n".join(faults) + "\n</FailureEvents>\n"
                 "<IndicatorEvents>\n" + "\n".join(indicators) + "\n</IndicatorEvents>\n</FailureTypes>\n")
    ftm = faudes.FailureTypeMap()
    ftm.Read(str(path))
    return ftm


def indicator_diagnosable(g, ftm) -> bool:
    """The three-argument IsIndicatorEventDiagnosable on a System ``g``."""
    import _faudes

    fn = getattr(ctypes.CDLL(_faudes.__file__), SYMBOL)
    fn.restype = ctypes.c_bool
    fn.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    report = ctypes.create_string_buffer(32)      # std::string: data pointer, size, local buffer
    ctypes.memmove(report, ctypes.byref(ctypes.c_void_p(ctypes.addressof(report) + 16)), 8)
    return bool(fn(int(g.this), int(ftm.this), ctypes.addressof(report)))
