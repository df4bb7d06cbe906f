(* Paparazzi's parser, xml-light 2.4, on each file named: "OK" or "REJECT<TAB>reason".
   DTDs are not loaded (prove off), as airlint judges the file alone. *)
let () =
  let p = XmlParser.make () in
  XmlParser.prove p false;
  XmlParser.resolve p (fun _ -> Dtd.check []);
  for i = 1 to Array.length Sys.argv - 1 do
    let f = Sys.argv.(i) in
    try ignore (XmlParser.parse p (XmlParser.SFile f)); Printf.printf "OK\n"
    with
    | Xml.Error e -> Printf.printf "REJECT\t%s\n" (Xml.error e)
    | e -> Printf.printf "REJECT\t%s\n" (Printexc.to_string e)
  done
