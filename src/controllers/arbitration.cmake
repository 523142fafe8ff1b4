#Role arbitration(gain tables, time - varying alpha, switching) : part of phrisim_controllers.
target_sources(phrisim_controllers PRIVATE ${CMAKE_CURRENT_LIST_DIR} /
               gain_table.cc ${CMAKE_CURRENT_LIST_DIR} / arbitration.cc)
