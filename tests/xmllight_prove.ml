(* Paparazzi's parser, xml-light 2.4, proving each file named against the DTD its DOCTYPE
   names, as Paparazzi's ExtXml.parse_file does (Xml.parse_file: the DTD is looked up relative
   to the file's folder). Prints "OK" or "REJECT<TAB>kind<TAB>message" for each file. *)
let () =
  for i = 1 to Array.length Sys.argv - 1 do
    let f = Sys.argv.(i) in
    try ignore (Xml.parse_file f); print_string "OK\n"
    with
    | Xml.Error e -> Printf.printf "REJECT\tparse\t%s\n" (Xml.error e)
    | Xml.File_not_found name -> Printf.printf "REJECT\tnotfound\t%s\n" name
    | Dtd.Parse_error e -> Printf.printf "REJECT\tdtdparse\t%s\n" (Dtd.parse_error e)
    | Dtd.Check_error e -> Printf.printf "REJECT\tdtdcheck\t%s\n" (Dtd.check_error e)
    | Dtd.Prove_error e -> Printf.printf "REJECT\tprove\t%s\n" (Dtd.prove_error e)
    | e -> Printf.printf "REJECT\tother\t%s\n" (Printexc.to_string e)
  done
