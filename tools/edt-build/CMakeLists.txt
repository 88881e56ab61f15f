idem_tool(edt-build SOURCES main.cpp DEPENDS idem::levelset)
